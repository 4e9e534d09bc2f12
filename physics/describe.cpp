#include "physics/describe.hpp"

#include <cstdio>

namespace sph {

std::string describeNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string describeFlag(bool v) {
    return v ? "true" : "false";
}

std::string describeVector(const std::array<double, 3>& v) {
    std::string s = "["; // appended, not "[" + ...: that trips GCC 12's -Wrestrict (GCC bug 105329)
    s += describeNumber(v[0]) + ", " + describeNumber(v[1]) + ", " + describeNumber(v[2]);
    return s + "]";
}

std::string describeViscosity(const std::optional<ArtificialViscosity>& av) {
    if (!av) return "";
    return ", artificial viscosity alpha=" + describeNumber(av->alpha) + " beta=" + describeNumber(av->beta) +
           " eta=" + describeNumber(av->eta);
}

} // namespace sph
