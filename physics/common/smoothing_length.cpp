#include "physics/common/smoothing_length.hpp"

#include <cmath>

#include "core/parallel.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string SmoothingLengthUpdate::describe() const {
    return mode == SmoothingLengthMode::Density ? "mode=density" : "mode=rate";
}

std::vector<FieldUse> SmoothingLengthUpdate::fields() const {
    if (mode == SmoothingLengthMode::Rate)
        return {{field::smoothing_length, FieldKind::Scalar, false},
                {field::density, FieldKind::Scalar, false},
                {field::density_rate, FieldKind::Scalar, false},
                rateOf(field::smoothing_length_rate, FieldKind::Scalar, field::smoothing_length)};
    return {{field::smoothing_length, FieldKind::Scalar, true},
            {field::density, FieldKind::Scalar, false},
            {field::smoothing_length_reference, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void SmoothingLengthUpdate::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict rho = p.data(field::density);
    const Real invDim = Real(1) / Real(Dim);
    if (mode == SmoothingLengthMode::Rate) {
        const Real* __restrict drho = p.data(field::density_rate);
        Real* __restrict dh = p.data(field::smoothing_length_rate);
        parallelFor(0, n, [&](std::int64_t i) { dh[i] = -invDim * h[i] / rho[i] * drho[i]; });
        return;
    }
    Real* __restrict href = p.data(field::smoothing_length_reference);
    parallelFor(0, n, [&](std::int64_t i) {
        const Real root = std::pow(rho[i], invDim);
        if (href[i] == 0) href[i] = h[i] * root; // first call: remember h0 rho0^(1/d)
        h[i] = href[i] / root;
    });
}

template void SmoothingLengthUpdate::run<1, double>(const PassContext<1, double>&) const;
template void SmoothingLengthUpdate::run<2, double>(const PassContext<2, double>&) const;
template void SmoothingLengthUpdate::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
