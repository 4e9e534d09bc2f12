#include "physics/water/eulerian.hpp"

#include <algorithm>

#include "core/simd_isa.hpp"
#include "physics/corrections/gradient_correction.hpp"
#include "physics/describe.hpp"
#include "physics/water/edac.hpp"
#include "physics/water/water_lanes.hpp"

namespace sph {

std::string EulerianAdvection::describe() const {
    return "fixed nodes, convective terms, corrected_gradient=" + describeFlag(correctedGradient);
}

std::vector<FieldUse> EulerianAdvection::fields() const {
    std::vector<FieldUse> f{{field::mass, FieldKind::Scalar, false},
                            {field::smoothing_length, FieldKind::Scalar, false},
                            {field::density, FieldKind::Scalar, false},
                            {field::velocity, FieldKind::Vector, false},
                            {field::acceleration, FieldKind::Vector, false}, // added to: the momentum pass comes first
                            rateOf(field::acceleration, FieldKind::Vector, field::velocity),
                            {field::density_rate, FieldKind::Scalar, false}, // the continuity pass comes first
                            rateOf(field::density_rate, FieldKind::Scalar, field::density),
                            rateOf(field::mass_rate, FieldKind::Scalar, field::mass)};
    if (correctedGradient) f.push_back({field::gradient_correction, FieldKind::Tensor, false});
    return f;
}

namespace {

// The advected scalars beside the velocity: density always, then pressure (edac) and internal energy when integrated.
constexpr int kMaxScalars = kEulerianScalars; // density, pressure, internal energy (water_lanes.hpp)

template <int Dim, class Real>
struct AdvectionBody {
    struct Acc {
        Real gv[Dim][Dim]; // sum_j V_j (v^a_j - v^a_i) grad^b W_ij at [a][b]
        Real gs[kMaxScalars][Dim];
    };
    const Real* m;
    const Real* rho;
    std::array<const Real*, Dim> v;
    std::array<Real*, Dim> acc;
    int scalars;
    std::array<const Real*, kMaxScalars> f; // the advected scalars
    std::array<Real*, kMaxScalars> rate;    // and their rates
    Real* massRate;
    std::array<const Real*, Dim * Dim> L{}; // the correction, when used
    bool corrected;

    Acc begin(std::size_t) const { return Acc{}; }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
        const Real vol = m[j] / rho[j];
        for (int c = 0; c < Dim; ++c) {
            const Real dv = vol * (v[c][j] - v[c][i]);
            for (int b = 0; b < Dim; ++b)
                a.gv[c][b] += dv * g.gradW[b];
        }
        for (int s = 0; s < scalars; ++s) {
            const Real df = vol * (f[s][j] - f[s][i]);
            for (int b = 0; b < Dim; ++b)
                a.gs[s][b] += df * g.gradW[b];
        }
    }
    // v_i . grad f_i from the raw sum g = sum_j V_j (f_j - f_i) grad_i W_ij: grad f = g, or L_i g when corrected.
    Real along(std::size_t i, const Real* Li, const Real* g) const {
        Real grad[Dim];
        if (corrected)
            applyCorrection<Dim>(Li, g, grad);
        else
            std::copy(g, g + Dim, grad);
        Real out = 0;
        for (int a = 0; a < Dim; ++a)
            out += v[a][i] * grad[a];
        return out;
    }
    void end(std::size_t i, const Acc& a) const {
        Real Li[Dim * Dim] = {};
        if (corrected) loadCorrection<Dim>(L, i, Li);
        for (int c = 0; c < Dim; ++c)
            acc[c][i] -= along(i, Li, a.gv[c]);
        for (int s = 0; s < scalars; ++s)
            rate[s][i] -= along(i, Li, a.gs[s]);
        massRate[i] = m[i] / rho[i] * rate[0][i]; // rate[0]: the density's, now complete
    }
};

} // namespace

template <int Dim, class Real>
void EulerianAdvection::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const auto& cp = std::as_const(p);
    AdvectionBody<Dim, Real> body{cp.data(field::mass),
                                  cp.data(field::density),
                                  cp.vector(field::velocity),
                                  p.vector(field::acceleration),
                                  0,
                                  {},
                                  {},
                                  p.data(field::mass_rate),
                                  {},
                                  correctedGradient};
    auto add = [&](std::string_view value, std::string_view rate) {
        body.f[static_cast<std::size_t>(body.scalars)] = cp.data(value);
        body.rate[static_cast<std::size_t>(body.scalars)] = p.data(rate);
        ++body.scalars;
    };
    add(field::density, field::density_rate);
    if (p.hasField(field::pressure_rate)) add(field::pressure, field::pressure_rate);
    if (p.hasField(field::internal_energy_rate)) add(field::internal_energy, field::internal_energy_rate);
    if (correctedGradient)
        for (int k = 0; k < Dim * Dim; ++k)
            body.L[static_cast<std::size_t>(k)] = cp.data(field::gradient_correction, k);
    if (ctx.hsym != HSymmetrisation::AveragedKernel && !scalarPairLoops()) { // the row sums on lanes: the same bits
        EulerianLaneArgs<Dim, Real> args;
        args.in = laneInput(ctx, Rows::Moving);
        args.m = body.m;
        args.rho = body.rho;
        args.v = body.v;
        args.f = body.f;
        args.scalars = body.scalars;
        runLaneSumsInto<typename AdvectionBody<Dim, Real>::Acc, kEulerianSums<Dim>>(
            args, eulerianBlock<Dim, Real>(ctx.kernel), body);
        return;
    }
    runPairPass(ctx, body, Rows::Moving);
}

template void EulerianAdvection::run<1, double>(const PassContext<1, double>&) const;
template void EulerianAdvection::run<2, double>(const PassContext<2, double>&) const;
template void EulerianAdvection::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
