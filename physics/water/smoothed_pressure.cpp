#include "physics/water/smoothed_pressure.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "physics/describe.hpp"
#include "physics/gas/gradh_density.hpp"

namespace sph {

void SmoothedPressure::validate() const {
    if (!(gamma > 1)) throw InvalidArgument("smoothed_pressure: gamma must be > 1, got " + std::to_string(gamma));
}

std::string SmoothedPressure::describe() const {
    return "gamma=" + formatNumber(gamma);
}

std::vector<FieldUse> SmoothedPressure::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::internal_energy, FieldKind::Scalar, false},
            {field::pressure, FieldKind::Scalar, true},
            {field::sound_speed, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void SmoothedPressure::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const auto& list = ctx.neighbours;
    const auto x = std::as_const(p).positions();
    const Real* __restrict m = p.data(field::mass);
    const Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict u = p.data(field::internal_energy);
    Real* __restrict pr = p.data(field::pressure);
    Real* __restrict c = p.data(field::sound_speed);
    const auto& box = ctx.box;
    const Real g = Real(gamma);
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        parallelForDynamic(
            0, n,
            [&](std::int64_t ii) {
                const auto i = static_cast<std::size_t>(ii);
                const Real hi = h[i];
                Real sum = m[i] * u[i] * K::W(Real(0), hi);
                for (const std::uint32_t j : list.neighbours(i)) {
                    Real r2 = 0;
                    for (int d = 0; d < Dim; ++d) {
                        const Real dx = box.minimumImage(x[d][i] - x[d][j], d);
                        r2 += dx * dx;
                    }
                    sum += m[j] * u[j] * K::W(std::sqrt(r2), hi);
                }
                pr[i] = (g - 1) * sum;
                c[i] = std::sqrt(g * (g - 1) * std::max(u[i], Real(0)));
            },
            n >= kGasParallelFrom);
    });
}

template void SmoothedPressure::run<1, double>(const PassContext<1, double>&) const;
template void SmoothedPressure::run<2, double>(const PassContext<2, double>&) const;
template void SmoothedPressure::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
