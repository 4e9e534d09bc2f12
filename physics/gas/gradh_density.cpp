#include "physics/gas/gradh_density.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "physics/describe.hpp"
#include "physics/gas/gas_lanes.hpp"

namespace sph {

void GradhDensity::validate() const {
    if (!(eta > 0)) throw InvalidArgument("gradh_density: eta must be > 0 (about 1.2), got " + std::to_string(eta));
    if (!(tolerance > 0 && tolerance < 0.1))
        throw InvalidArgument("gradh_density: tolerance must be in (0, 0.1), got " + std::to_string(tolerance));
    if (maxIterations < 1)
        throw InvalidArgument("gradh_density: max_iterations must be >= 1, got " + std::to_string(maxIterations));
}

std::string GradhDensity::describe() const {
    return "eta=" + formatNumber(eta) + " tolerance=" + formatNumber(tolerance) +
           " max_iterations=" + std::to_string(maxIterations);
}

std::vector<FieldUse> GradhDensity::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::velocity, FieldKind::Vector, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, true},
            {field::density, FieldKind::Scalar, true},
            {field::gradh_omega, FieldKind::Scalar, true},
            {field::velocity_divergence, FieldKind::Scalar, true},
            {field::velocity_curl, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void GradhDensity::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const auto& list = ctx.neighbours;
    const auto x = std::as_const(p).positions();
    const auto v = std::as_const(p).vector(field::velocity);
    const Real* m = p.data(field::mass);
    Real* h = p.data(field::smoothing_length);
    Real* rho = p.data(field::density);
    Real* omega = p.data(field::gradh_omega);
    Real* divv = p.data(field::velocity_divergence);
    Real* curl = p.data(field::velocity_curl);
    // The rows on SIMD lanes over blocks of particles (gas_lanes.hpp): the same bits as one particle at a time.
    GradhLaneArgs<Dim, Real> args;
    args.list = &list;
    args.box = ctx.box;
    args.x = x;
    args.v = v;
    args.m = m;
    args.h = h;
    args.rho = rho;
    args.omega = omega;
    args.divv = divv;
    args.curl = curl;
    args.etaD = Real(std::pow(eta, Dim));
    args.tol = Real(tolerance);
    args.grow = Real(searchScale);
    args.maxIterations = maxIterations;
    args.n = static_cast<std::int64_t>(p.size());
    const auto block = gradhBlock<Dim, Real>(ctx.kernel);
    std::int64_t failed = -1;
    parallelForDynamicWith(
        0, (args.n + kGasLanes - 1) / kGasLanes, [] { return GasLaneScratch<Real>{}; },
        [&](std::int64_t b, GasLaneScratch<Real>& scratch) {
            const std::int64_t f = block(args, b * kGasLanes, scratch);
            if (f >= 0) {
#pragma omp critical(gradh_failed)
                if (failed < 0 || f < failed) failed = f;
            }
        },
        args.n >= kGasParallelFrom, 256 / kGasLanes);
    if (failed >= 0) {
        const auto i = static_cast<std::size_t>(failed);
        throw InvalidState("gradh_density: Newton-Raphson for h did not converge in " + std::to_string(maxIterations) +
                           " iterations for particle id " + std::to_string(p.ids()[i]) +
                           " (h = " + std::to_string(h[i]) + ", " + std::to_string(list.count(i)) +
                           " neighbours); raise gradh_density.max_iterations or check for overlapping particles");
    }
}

template void GradhDensity::run<1, double>(const PassContext<1, double>&) const;
template void GradhDensity::run<2, double>(const PassContext<2, double>&) const;
template void GradhDensity::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
