#include "physics/walls/wall_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/parallel.hpp"
#include "core/simd_isa.hpp"
#include "physics/describe.hpp"
#include "physics/water/water_lanes.hpp"

namespace sph {

std::string WallPressure::describe() const {
    std::string s = slip == WallSlip::NoSlip ? "slip=no_slip" : "slip=free_slip";
    s += ", wall eos (" + eos.describe() + ")";
    if (gravity != std::array<double, 3>{0, 0, 0}) s += ", gravity " + describeVector(gravity);
    if (tension) s += ", tension allowed";
    if (viscous) s += ", ghost velocity for the viscous term";
    return s;
}

std::vector<FieldUse> WallPressure::fields() const {
    std::vector<FieldUse> f = {
        {field::smoothing_length, FieldKind::Scalar, false}, {field::density, FieldKind::Scalar, false},
        {field::pressure, FieldKind::Scalar, false},         {field::velocity, FieldKind::Vector, false},
        boundaryValue(field::density, FieldKind::Scalar),    boundaryValue(field::pressure, FieldKind::Scalar),
        boundaryValue(field::sound_speed, FieldKind::Scalar)};
    if (viscous) f.push_back(boundaryValue(field::viscous_velocity, FieldKind::Vector));
    return f;
}

void WallPressure::validate() const {
    if (eos.type != EosType::Tait)
        throw InvalidArgument("wall_pressure: the wall density is the inverse of the tait equation of state, which the "
                              "walls need (use fixed boundary particles, boundary = \"dynamic\", with another one)");
    eos.validate();
    for (double g : gravity)
        if (!std::isfinite(g)) throw InvalidArgument("wall_pressure: gravity components must be finite");
}

template <int Dim, class Real>
void WallPressure::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const std::size_t n = p.size(), nf = ctx.movingCount();
    if (nf == n) return;
    const auto x = std::as_const(p).positions();
    const Real* __restrict h = p.data(field::smoothing_length);
    Real* __restrict rho = p.data(field::density);
    Real* __restrict pr = p.data(field::pressure);
    Real* __restrict c = p.data(field::sound_speed);
    const auto v = std::as_const(p).vector(field::velocity);
    std::array<Real*, Dim> vv{};
    if (viscous) {
        vv = p.vector(field::viscous_velocity);
        for (int d = 0; d < Dim; ++d)
            std::copy_n(v[d], nf, vv[d]);
    }
    const std::size_t* offsets = ctx.neighbours.offsets.data();
    const std::uint32_t* indices = ctx.neighbours.indices.data();
    const Box<Dim, Real>& box = ctx.box;
    const HSymmetrisation hsym = ctx.hsym;
    Real g[Dim];
    for (int d = 0; d < Dim; ++d)
        g[d] = Real(gravity[static_cast<std::size_t>(d)]);
    const Real rho0 = Real(eos.rho0), c0 = Real(eos.c0), gamma = Real(eos.gamma);
    const Real B = c0 * c0 * rho0 / gamma;
    const bool allowTension = tension;
    const std::int64_t first = static_cast<std::int64_t>(nf), last = static_cast<std::int64_t>(n);
    // A wall particle's pressure, density, sound speed and (viscous) velocity from its row's sums over the fluid.
    auto finish = [&](std::size_t w, Real sumW, Real sumP, Real minP, const Real* sumV, const Real* sumRhoX) {
        Real pw = 0;
        if (sumW > 0) {
            Real hydro = 0;
            for (int d = 0; d < Dim; ++d)
                hydro += g[d] * sumRhoX[d];
            pw = (sumP + hydro) / sumW;
        }
        // A wall pushes but never pulls, unless asked: p_w >= 0 (the extrapolated hydrostatic term goes negative
        // above a free surface), and p_w >= -p_f for every fluid neighbour f, so that the pair's pressure term
        // p_f / rho_f^2 + p_w / rho_w^2 is not negative (a film under tension would otherwise stick to the wall and
        // be drawn into it). With tension allowed, a tension beyond -0.99 B (rho_w -> 0) is held there.
        pw = allowTension ? std::max(pw, Real(-0.99) * B) : std::max(pw, -minP);
        const Real ratio = std::pow(pw / B + 1, 1 / gamma);
        pr[w] = pw;
        rho[w] = rho0 * ratio;
        c[w] = c0 * std::pow(ratio, Real(0.5) * (gamma - 1));
        if (viscous)
            for (int d = 0; d < Dim; ++d) {
                const Real mean = sumW > 0 ? sumV[d] / sumW : v[d][w];
                vv[d][w] = slip == WallSlip::NoSlip ? 2 * v[d][w] - mean : mean;
            }
    };
    if (hsym != HSymmetrisation::AveragedKernel && !scalarPairLoops()) { // the row sums on lanes: the same bits
        WallPressureLaneArgs<Dim, Real> args;
        args.in = laneInput(ctx, Rows::All);
        args.in.first = first;
        args.rho = rho;
        args.p = pr;
        args.v = v;
        args.fluid = nf;
        runLaneSums<kWallPressureSums<Dim>>(
            args, wallPressureBlock<Dim, Real>(ctx.kernel),
            [&](std::size_t w, const Real* s) { finish(w, s[0], s[1], s[2], s + 3, s + 3 + Dim); });
        return;
    }
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        // Each wall particle reads only fluid particles and writes only itself: rows are independent.
        parallelFor(first, last, [&](std::int64_t ww) {
            const auto w = static_cast<std::size_t>(ww);
            Real sumW = 0, sumP = 0, sumV[Dim] = {}, sumRhoX[Dim] = {}, minP = 0;
            for (std::size_t k = offsets[w]; k < offsets[w + 1]; ++k) {
                const std::size_t f = indices[k];
                if (f >= nf) continue; // another wall particle
                Real dx[Dim], r2 = 0;
                for (int d = 0; d < Dim; ++d) {
                    dx[d] = box.minimumImage(x[d][w] - x[d][f], d);
                    r2 += dx[d] * dx[d];
                }
                Real W, dW;
                if (hsym == HSymmetrisation::AveragedKernel) {
                    Real wa, da, wb, db;
                    K::evaluate(std::sqrt(r2), h[w], wa, da);
                    K::evaluate(std::sqrt(r2), h[f], wb, db);
                    W = Real(0.5) * (wa + wb);
                } else {
                    K::evaluate(std::sqrt(r2), symmetricH(hsym, h[w], h[f]), W, dW);
                }
                sumW += W;
                sumP += pr[f] * W;
                minP = std::min(minP, pr[f]);
                for (int d = 0; d < Dim; ++d) {
                    sumV[d] += v[d][f] * W;
                    sumRhoX[d] += rho[f] * dx[d] * W;
                }
            }
            finish(w, sumW, sumP, minP, sumV, sumRhoX);
        });
    });
}

template void WallPressure::run<1, double>(const PassContext<1, double>&) const;
template void WallPressure::run<2, double>(const PassContext<2, double>&) const;
template void WallPressure::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
