#pragma once
/// @file
/// @brief The pair bodies of the momentum and energy passes (the formulas are documented in momentum.hpp and
/// energy.hpp), as types of their own so the simulation can also run them fused in one loop over the pairs
/// (momentum_energy.hpp): the same expressions in the same order, so fused and separate give identical bits.
#include <array>
#include <cmath>
#include <utility>

#include "physics/common/density.hpp"
#include "physics/common/energy.hpp"
#include "physics/common/momentum.hpp"
#include "physics/common/pressure_factors.hpp"
#include "physics/corrections/gradient_correction.hpp"
#include "physics/pass_context.hpp"

namespace sph {

/// @brief The pair geometry with grad W replaced by the pair-corrected gradient (gradient_correction.hpp).
template <int Dim, class Real>
inline PairGeometry<Dim, Real> correctedGeometry(const std::array<const Real*, Dim * Dim>& L, std::size_t i,
                                                 std::size_t j, const PairGeometry<Dim, Real>& g) {
    PairGeometry<Dim, Real> c = g;
    pairCorrectedGradient<Dim>(L, i, j, g.gradW, c.gradW);
    return c;
}

/// @brief The pair body of the continuity pass (density.hpp): drho_i/dt = sum_j m_j v_ij . grad W ("mass"), or
/// rho_i sum_j m_j / rho_j v_ij . grad W ("rho_weighted").
template <int Dim, class Real>
struct ContinuityBody {
    const Real* m;
    const Real* rho;
    std::array<const Real*, Dim> v;
    Real* drho;
    bool weighted;
    Real begin(std::size_t) const { return Real(0); }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Real& acc) const {
        Real vdotg = 0;
        for (int d = 0; d < Dim; ++d)
            vdotg += (v[d][i] - v[d][j]) * g.gradW[d];
        acc += (weighted ? m[j] / rho[j] : m[j]) * vdotg;
    }
    void end(std::size_t i, Real acc) const { drho[i] = weighted ? rho[i] * acc : acc; }
};

/// @brief A ContinuityBody reading the particles' fields.
template <int Dim, class Real>
ContinuityBody<Dim, Real> makeContinuityBody(const ContinuityDensity& c, Particles<Dim, Real>& p) {
    const bool weighted = c.form == ContinuityForm::RhoWeighted; // the mass form reads no density (its fields())
    return {p.data(field::mass), weighted ? p.data(field::density) : nullptr, std::as_const(p).vector(field::velocity),
            p.data(field::density_rate), weighted};
}

/// x.grad W / (r^2 + eta2 h^2) of the Morris viscous term; 0 for a coincident pair without a guard (r = 0, eta2 = 0:
/// x.grad W is 0 there, and (1/r) dW/dr stays finite for every kernel here).
template <int Dim, class Real>
inline Real morrisRatio(Real xdotg, const PairGeometry<Dim, Real>& g, Real eta2) {
    const Real denom = g.r2 + eta2 * g.h * g.h;
    return denom > 0 ? xdotg / denom : Real(0);
}

template <int Dim, class Real>
struct MomentumBody {
    struct Acc {
        Real a[Dim];
    };
    const Real* m;
    const Real* rho;
    const Real* q;
    const Real* w;
    const Real* c;
    std::array<const Real*, Dim> v;
    std::array<const Real*, Dim> vv; // v_j of the Morris term: `viscous_velocity` where walls set it, else v
    std::array<const Real*, Dim * Dim> eps;
    std::array<Real*, Dim> acc;
    std::array<const Real*, Dim * Dim> L; // gradient_correction, when corrected
    ArtificialViscosity pi;
    Real mu;
    Real eta2; // the Morris guard (eta h)^2 over h^2
    Real g[Dim];
    bool symmetric, av, viscous, morris, corrected;
    Acc begin(std::size_t) const { return Acc{}; }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& geo, Acc& a) const {
        if (corrected)
            pairWith(i, j, correctedGeometry(L, i, j, geo), a);
        else
            pairWith(i, j, geo, a);
    }
    void pairWith(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& geo, Acc& a) const {
        const Real wij = w[i] * w[j];
        const Real wi = symmetric ? w[i] : wij;
        const Real wj = symmetric ? w[j] : wij;
        Real P = symmetric ? q[i] + q[j] : (q[i] + q[j]) * wij;
        if (av) {
            Real vdotx = 0;
            for (int d = 0; d < Dim; ++d)
                vdotx += (v[d][i] - v[d][j]) * geo.dx[d];
            P += pi(vdotx, geo.r2, geo.h, c[i], c[j], rho[i], rho[j]);
        }
        for (int d = 0; d < Dim; ++d)
            a.a[d] -= m[j] * P * geo.gradW[d];
        if (viscous && morris) {
            const Real K = morrisCoefficient(i, j, geo);
            for (int d = 0; d < Dim; ++d)
                a.a[d] += m[j] * K * (v[d][i] - vv[d][j]);
        } else if (viscous) {
            for (int x = 0; x < Dim; ++x) {
                Real s = 0;
                for (int y = 0; y < Dim; ++y)
                    s += (eps[x * Dim + y][i] * wi + eps[x * Dim + y][j] * wj) * geo.gradW[y];
                a.a[x] += m[j] * mu * s;
            }
        }
    }
    /// Morris et al. (1997): (mu_i + mu_j) / (rho_i rho_j) x_ij . grad W / (r^2 + eta^2 h^2).
    Real morrisCoefficient(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g) const {
        Real xdotg = 0;
        for (int d = 0; d < Dim; ++d)
            xdotg += g.dx[d] * g.gradW[d];
        return 2 * mu / (rho[i] * rho[j]) * morrisRatio(xdotg, g, eta2);
    }
    void end(std::size_t i, const Acc& a) const {
        for (int d = 0; d < Dim; ++d)
            acc[d][i] = a.a[d] + g[d];
    }
};

/// @brief A MomentumBody reading the particles' fields and the pressure factors.
template <int Dim, class Real>
MomentumBody<Dim, Real> makeMomentumBody(const Momentum& mom, Particles<Dim, Real>& pm,
                                         const PressureFactors<Real>& factors) {
    MomentumBody<Dim, Real> b{};
    const auto& p = std::as_const(pm);
    b.av = mom.artificialViscosity.has_value();
    b.viscous = mom.viscosity != 0;
    b.morris = mom.viscousForm == ViscousForm::Morris;
    b.m = p.data(field::mass);
    b.rho = p.data(field::density);
    b.q = factors.q.data();
    b.w = factors.w.data();
    if (b.av) {
        b.c = p.data(field::sound_speed);
        b.v = p.vector(field::velocity);
        b.pi = *mom.artificialViscosity;
    }
    if (b.viscous && b.morris) {
        b.v = p.vector(field::velocity);
        b.vv = p.hasField(field::viscous_velocity) ? p.vector(field::viscous_velocity) : b.v;
    }
    if (b.viscous && !b.morris)
        for (int k = 0; k < Dim * Dim; ++k)
            b.eps[k] = p.data(field::strain_rate, k);
    b.acc = pm.vector(field::acceleration);
    b.corrected = mom.correctedGradient;
    if (b.corrected)
        for (int k = 0; k < Dim * Dim; ++k)
            b.L[k] = p.data(field::gradient_correction, k);
    b.mu = Real(mom.viscosity);
    b.eta2 = Real(mom.viscousEta * mom.viscousEta);
    for (int d = 0; d < Dim; ++d)
        b.g[d] = Real(mom.bodyForce[static_cast<std::size_t>(d)]);
    b.symmetric = mom.form == PressureForm::Symmetric;
    return b;
}

template <int Dim, class Real>
struct EnergyBody {
    const Real* m;
    const Real* rho;
    const Real* q;
    const Real* w;
    const Real* c;
    const Real* e;
    std::array<const Real*, Dim> v;
    std::array<const Real*, Dim * Dim> eps;
    Real* de;
    std::array<const Real*, Dim * Dim> L; // gradient_correction, when corrected
    ArtificialViscosity pi;
    ArtificialHeat heat;
    Real mu;
    Real eta2; // the Morris guard (eta h)^2 over h^2
    bool symmetric, av, viscous, conduct, morris, corrected;
    Real begin(std::size_t) const { return Real(0); }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Real& acc) const {
        if (corrected)
            pairWith(i, j, correctedGeometry(L, i, j, g), acc);
        else
            pairWith(i, j, g, acc);
    }
    void pairWith(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Real& acc) const {
        const Real P = symmetric ? q[i] + q[j] : (q[i] + q[j]) * w[i] * w[j];
        Real vdotg = 0, vdotx = 0, xdotg = 0;
        for (int d = 0; d < Dim; ++d) {
            const Real vij = v[d][i] - v[d][j];
            vdotg += vij * g.gradW[d];
            vdotx += vij * g.dx[d];
            xdotg += g.dx[d] * g.gradW[d];
        }
        const Real Pi = av ? pi(vdotx, g.r2, g.h, c[i], c[j], rho[i], rho[j]) : Real(0);
        acc += Real(0.5) * m[j] * (P + Pi) * vdotg;
        if (viscous && morris) { // the exact work of the Morris viscous force, -1/2 m_j K_ij |v_ij|^2 (>= 0)
            Real v2 = 0;
            for (int d = 0; d < Dim; ++d)
                v2 += (v[d][i] - v[d][j]) * (v[d][i] - v[d][j]);
            acc -= Real(0.5) * m[j] * 2 * mu / (rho[i] * rho[j]) * morrisRatio(xdotg, g, eta2) * v2;
        }
        if (conduct) {
            const Real eta = Real(pi.eta) * g.h;
            const Real denom = g.r2 + eta * eta;
            const Real phi = vdotx < 0 ? g.h * vdotx / denom : Real(0);
            const Real zeta = Real(heat.g1) * g.h * Real(0.5) * (c[i] + c[j]) + Real(heat.g2) * g.h * std::abs(phi);
            acc += 2 * m[j] * zeta / (Real(0.5) * (rho[i] + rho[j])) * (e[i] - e[j]) * xdotg / denom;
        }
    }
    void end(std::size_t i, Real acc) const {
        if (viscous && !morris) {
            Real ee = 0, trace = 0;
            for (int k = 0; k < Dim * Dim; ++k)
                ee += eps[k][i] * eps[k][i];
            for (int d = 0; d < Dim; ++d)
                trace += eps[d * Dim + d][i];
            // Below 3-D the flow is planar (or uniaxial): the strain rate's out-of-plane diagonal components,
            // -(2/3) div v each, are not stored but do dissipate: together they are trace^2 / (3 - Dim), which
            // makes the heating equal the viscous work of the momentum pass (tests/physics/common/passes_test.cpp).
            if constexpr (Dim < 3) ee += trace * trace / Real(3 - Dim);
            acc += mu / (2 * rho[i]) * ee;
        }
        de[i] = acc;
    }
};

/// @brief An EnergyBody reading the particles' fields and the pressure factors.
template <int Dim, class Real>
EnergyBody<Dim, Real> makeEnergyBody(const Energy& en, Particles<Dim, Real>& pm, const PressureFactors<Real>& factors) {
    EnergyBody<Dim, Real> b{};
    const auto& p = std::as_const(pm);
    b.m = p.data(field::mass);
    b.rho = p.data(field::density);
    b.q = factors.q.data();
    b.w = factors.w.data();
    b.e = p.data(field::internal_energy);
    b.v = p.vector(field::velocity);
    b.de = pm.data(field::internal_energy_rate);
    b.av = en.artificialViscosity.has_value();
    b.conduct = en.artificialHeat.has_value();
    if (b.av || b.conduct) b.c = p.data(field::sound_speed);
    if (b.av) b.pi = *en.artificialViscosity;
    if (b.conduct) b.heat = *en.artificialHeat;
    b.viscous = en.viscosity != 0;
    b.morris = en.viscousForm == ViscousForm::Morris;
    if (b.viscous && !b.morris)
        for (int k = 0; k < Dim * Dim; ++k)
            b.eps[k] = p.data(field::strain_rate, k);
    b.mu = Real(en.viscosity);
    b.eta2 = Real(en.viscousEta * en.viscousEta);
    b.corrected = en.correctedGradient;
    if (b.corrected)
        for (int k = 0; k < Dim * Dim; ++k)
            b.L[k] = p.data(field::gradient_correction, k);
    b.symmetric = en.form == PressureForm::Symmetric;
    return b;
}

/// @brief Momentum and energy in one walk over the pairs: geometry and kernel once per pair.
template <int Dim, class Real>
struct MomentumEnergyBody {
    MomentumBody<Dim, Real> momentum;
    EnergyBody<Dim, Real> energy;
    struct Acc {
        typename MomentumBody<Dim, Real>::Acc a;
        Real de;
    };
    Acc begin(std::size_t i) const { return {momentum.begin(i), energy.begin(i)}; }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& acc) const {
        momentum.pair(i, j, g, acc.a);
        energy.pair(i, j, g, acc.de);
    }
    void end(std::size_t i, const Acc& acc) const {
        momentum.end(i, acc.a);
        energy.end(i, acc.de);
    }
};

/// @brief Continuity and momentum in one walk over the pairs (continuity_momentum.hpp, the generic path).
template <int Dim, class Real>
struct ContinuityMomentumBody {
    ContinuityBody<Dim, Real> continuity;
    MomentumBody<Dim, Real> momentum;
    struct Acc {
        Real drho;
        typename MomentumBody<Dim, Real>::Acc a;
    };
    Acc begin(std::size_t i) const { return {continuity.begin(i), momentum.begin(i)}; }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& acc) const {
        continuity.pair(i, j, g, acc.drho);
        momentum.pair(i, j, g, acc.a);
    }
    void end(std::size_t i, const Acc& acc) const {
        continuity.end(i, acc.drho);
        momentum.end(i, acc.a);
    }
};

} // namespace sph
