#include "physics/describe.hpp"

namespace sph {

std::string describeFlag(bool v) {
    return v ? "true" : "false";
}

std::string describeVector(const std::array<double, 3>& v) {
    std::string s = "["; // appended, not "[" + ...: that trips GCC 12's -Wrestrict (GCC bug 105329)
    s += formatNumber(v[0]) + ", " + formatNumber(v[1]) + ", " + formatNumber(v[2]);
    return s + "]";
}

std::string describeViscosity(const std::optional<ArtificialViscosity>& av) {
    if (!av) return "";
    return ", artificial viscosity alpha=" + formatNumber(av->alpha) + " beta=" + formatNumber(av->beta) +
           " eta=" + formatNumber(av->eta);
}

} // namespace sph
