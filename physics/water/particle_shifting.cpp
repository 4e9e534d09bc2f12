#include "physics/water/particle_shifting.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/simd_isa.hpp"
#include "physics/describe.hpp"
#include "physics/water/water_lanes.hpp"

namespace sph {

std::string ParticleShifting::describe() const {
    std::string s = "coefficient=" + formatNumber(coefficient) + " speed=" + formatNumber(speed) +
                    " spacing=" + formatNumber(spacing) + " free_surface=" + describeFlag(freeSurface);
    if (freeSurface)
        s += " surface_threshold=" + (surfaceThreshold > 0 ? formatNumber(surfaceThreshold) : std::string("dim-0.5"));
    return s;
}

std::vector<FieldUse> ParticleShifting::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, false},
            {field::velocity, FieldKind::Vector, false},
            {field::acceleration, FieldKind::Vector, false},
            rateOf(field::acceleration, FieldKind::Vector, field::velocity),
            rateOf(field::shifting_velocity, FieldKind::Vector, field::position, RateRole::Drift)};
}

void ParticleShifting::validate() const {
    if (!(coefficient >= 0 && std::isfinite(coefficient)))
        throw InvalidArgument("particle_shifting: coefficient = " + std::to_string(coefficient) +
                              " must be >= 0 and finite (Sun et al. 2017 use 4)");
    if (!(speed > 0 && std::isfinite(speed)))
        throw InvalidArgument("particle_shifting: speed = " + std::to_string(speed) +
                              " must be > 0: the largest flow speed U (the shift scales with it)");
    if (!(spacing > 0 && std::isfinite(spacing)))
        throw InvalidArgument("particle_shifting: spacing = " + std::to_string(spacing) +
                              " must be > 0: the initial particle spacing dp");
    if (!(surfaceThreshold >= 0 && std::isfinite(surfaceThreshold)))
        throw InvalidArgument("particle_shifting: surface_threshold = " + std::to_string(surfaceThreshold) +
                              " must be >= 0 (0: the dimension - 0.5; Lind et al. 2012 use 1.5 in 2-D)");
}

template <int Dim, class Real>
void ParticleShifting::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const auto& cp = std::as_const(p);
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        struct Acc {
            Real du[Dim];
            Real gradV[Dim][Dim]; // d v_a / d x_b
            Real gradC[Dim];      // grad of the concentration sum_j V_j W_ij
            Real divR;            // div r = -sum_j V_j x_ij . grad_i W_ij
        };
        struct Body {
            const Real* m;
            const Real* rho;
            std::array<const Real*, Dim> v;
            std::array<Real*, Dim> out, acc;
            Real scale; // -C U
            Real dp;
            bool surface;
            Real threshold;
            Acc begin(std::size_t) const { return Acc{}; }
            void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
                Real f = g.w / K::W(dp, g.h);
                f *= f;
                const Real volume = m[j] / rho[j];
                const Real s = g.h * volume * (1 + Real(0.2) * f * f); // 1 + R f^4
                for (int b = 0; b < Dim; ++b) {
                    a.du[b] += s * g.gradW[b];
                    a.gradC[b] += volume * g.gradW[b];
                    a.divR -= volume * g.dx[b] * g.gradW[b];
                    for (int c = 0; c < Dim; ++c)
                        a.gradV[c][b] += volume * (v[c][j] - v[c][i]) * g.gradW[b];
                }
            }
            void end(std::size_t i, const Acc& a) const {
                Real du[Dim];
                for (int b = 0; b < Dim; ++b)
                    du[b] = scale * a.du[b];
                if (surface && a.divR < threshold) { // keep the tangential part: du - (du . n) n
                    Real norm2 = 0, dot = 0;
                    for (int b = 0; b < Dim; ++b)
                        norm2 += a.gradC[b] * a.gradC[b], dot += du[b] * a.gradC[b];
                    if (norm2 > 0)
                        for (int b = 0; b < Dim; ++b)
                            du[b] -= dot / norm2 * a.gradC[b];
                }
                for (int b = 0; b < Dim; ++b)
                    out[b][i] = du[b];
                for (int c = 0; c < Dim; ++c) { // the particle drifts with v + du: dv/dt gains (du . grad) v
                    Real adv = 0;
                    for (int b = 0; b < Dim; ++b)
                        adv += du[b] * a.gradV[c][b];
                    acc[c][i] += adv;
                }
            }
        } body{cp.data(field::mass),
               cp.data(field::density),
               cp.vector(field::velocity),
               p.vector(field::shifting_velocity),
               p.vector(field::acceleration),
               Real(-coefficient * speed),
               Real(spacing),
               freeSurface,
               Real(surfaceThreshold > 0 ? surfaceThreshold : Dim - 0.5)};
        if (ctx.hsym != HSymmetrisation::AveragedKernel && !scalarPairLoops()) { // row sums on lanes: the same bits
            ShiftingLaneArgs<Dim, Real> args;
            args.in = laneInput(ctx, Rows::Moving); // the fixed wall particles do not drift
            args.m = body.m;
            args.rho = body.rho;
            args.v = body.v;
            args.dp = body.dp;
            runLaneSumsInto<Acc, kShiftingSums<Dim>>(args, shiftingBlock<Dim, Real>(ctx.kernel), body);
            return;
        }
        auto in = ctx.pairInput();
        in.rows = ctx.movingCount(); // the fixed wall particles do not drift
        runPairLoop<K>(ctx.hsym, in, body);
    });
}

template void ParticleShifting::run<1, double>(const PassContext<1, double>&) const;
template void ParticleShifting::run<2, double>(const PassContext<2, double>&) const;
template void ParticleShifting::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
