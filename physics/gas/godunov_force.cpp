#include "physics/gas/godunov_force.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "physics/describe.hpp"
#include "physics/gas/gradh_density.hpp"

namespace sph {

void GodunovForce::validate() const {
    if (!(gamma > 1 && std::isfinite(gamma)))
        throw InvalidArgument("godunov_force: gamma must be > 1 (the ideal gas's), got " + std::to_string(gamma));
    if (order != 1 && order != 2)
        throw InvalidArgument("godunov_force: order must be 1 or 2, got " + std::to_string(order));
}

std::string GodunovForce::describe() const {
    return "gamma=" + formatNumber(gamma) + " order=" + std::to_string(order);
}

std::vector<FieldUse> GodunovForce::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::velocity, FieldKind::Vector, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, false},
            {field::pressure, FieldKind::Scalar, false},
            {field::gradh_omega, FieldKind::Scalar, false},
            rateOf(field::acceleration, FieldKind::Vector, field::velocity),
            rateOf(field::internal_energy_rate, FieldKind::Scalar, field::internal_energy)};
}

namespace {

// Toro (2009) eqs. 4.6-4.7 and 4.37: f_K(p) and f_K'(p) of one side (shock for p > p_K, rarefaction otherwise).
inline void side(double p, double rho, double pk, double c, double g, double& f, double& df) {
    if (p > pk) {
        const double A = 2 / ((g + 1) * rho), B = (g - 1) / (g + 1) * pk, s = std::sqrt(A / (p + B));
        f = (p - pk) * s;
        df = s * (1 - (p - pk) / (2 * (B + p)));
    } else {
        const double ratio = std::pow(p / pk, (g - 1) / (2 * g));
        f = 2 * c / (g - 1) * (ratio - 1);
        df = ratio * (pk / p) / (rho * c); // (p/p_K)^(-(g+1)/(2g)) / (rho c)
    }
}

// The star pressure and velocity of the Riemann problem (rhoL, uL, pL) | (rhoR, uR, pR), rho, p > 0 (Toro ch. 4):
// Newton-Raphson from the PVRS guess to a relative change below 1e-10; P* = 0 where the states generate vacuum.
inline void starState(double rl, double ul, double pl, double rr, double ur, double pr, double g, double& pStar,
                      double& uStar) {
    const double cl = std::sqrt(g * pl / rl), cr = std::sqrt(g * pr / rr), du = ur - ul;
    if (2 * (cl + cr) / (g - 1) <= du) { // vacuum between two rarefactions (Toro 4.40)
        pStar = 0;
        uStar = 0.5 * (ul + ur);
        return;
    }
    const double floor = 1e-12 * std::min(pl, pr);
    double p = std::max(floor, 0.5 * (pl + pr) - 0.125 * du * (rl + rr) * (cl + cr));
    double fl = 0, dfl = 0, fr = 0, dfr = 0;
    for (int it = 0; it < 30; ++it) {
        side(p, rl, pl, cl, g, fl, dfl);
        side(p, rr, pr, cr, g, fr, dfr);
        const double next = std::max(floor, p - (fl + fr + du) / (dfl + dfr));
        const bool done = std::abs(next - p) < 1e-10 * 0.5 * (next + p);
        p = next;
        if (done) break;
    }
    side(p, rl, pl, cl, g, fl, dfl);
    side(p, rr, pr, cr, g, fr, dfr);
    pStar = p;
    uStar = 0.5 * (ul + ur) + 0.5 * (fr - fl);
}

template <class Real>
inline Real minmod(Real a, Real b) {
    if (a * b <= 0) return Real(0);
    return std::abs(a) < std::abs(b) ? a : b;
}

} // namespace

template <int Dim, class Real>
void GodunovForce::run(const PassContext<Dim, Real>& ctx) const {
    auto& pm = ctx.particles;
    const auto& p = std::as_const(pm);
    const auto& list = ctx.neighbours;
    const auto& box = ctx.box;
    const auto x = p.positions();
    const auto v = p.vector(field::velocity);
    const Real* __restrict m = p.data(field::mass);
    const Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict rho = p.data(field::density);
    const Real* __restrict pr = p.data(field::pressure);
    const Real* __restrict omega = p.data(field::gradh_omega);
    const auto acc = pm.vector(field::acceleration);
    Real* __restrict du = pm.data(field::internal_energy_rate);
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    const auto N = static_cast<std::size_t>(n);
    const bool second = order == 2;
    // Per particle: q_i = P_i / (Omega_i rho_i^2), and for second order the gradients of rho, P (Dim each) and v
    // (Dim x Dim, component a's gradient at [a Dim + b]).
    std::vector<Real> q(N), gRho(second ? N * Dim : 0), gP(second ? N * Dim : 0), gV(second ? N * Dim * Dim : 0);
    for (std::size_t i = 0; i < N; ++i)
        q[i] = Real(1) / (omega[i] * rho[i] * rho[i]);
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        const Real kappa = Real(K::kappa);
        if (second) {
            parallelForDynamic(
                0, n,
                [&](std::int64_t ii) {
                    const auto i = static_cast<std::size_t>(ii);
                    Real sr[Dim] = {}, sp[Dim] = {}, sv[Dim * Dim] = {};
                    for (const std::uint32_t jj : list.neighbours(i)) {
                        const std::size_t j = jj;
                        Real dx[Dim], r2 = 0;
                        for (int d = 0; d < Dim; ++d) {
                            dx[d] = box.minimumImage(x[d][i] - x[d][j], d);
                            r2 += dx[d] * dx[d];
                        }
                        if (!(r2 < kappa * kappa * h[i] * h[i]) || !(r2 > 0)) continue;
                        const Real r = std::sqrt(r2);
                        Real w, dw;
                        K::evaluate(r, h[i], w, dw);
                        for (int b = 0; b < Dim; ++b) {
                            const Real g = m[j] * dw * dx[b] / r; // m_j grad_i W_ij(h_i), component b
                            sr[b] += (rho[i] - rho[j]) * g;
                            sp[b] += (pr[i] - pr[j]) * g;
                            for (int a = 0; a < Dim; ++a)
                                sv[a * Dim + b] += (v[a][i] - v[a][j]) * g;
                        }
                    }
                    const Real scale = -1 / (omega[i] * rho[i]);
                    for (int b = 0; b < Dim; ++b) {
                        gRho[i * Dim + b] = scale * sr[b];
                        gP[i * Dim + b] = scale * sp[b];
                        for (int a = 0; a < Dim; ++a)
                            gV[(i * Dim + a) * Dim + b] = scale * sv[a * Dim + b];
                    }
                },
                n >= kGasParallelFrom);
        }
        const double g = gamma;
        parallelForDynamic(
            0, n,
            [&](std::int64_t ii) {
                const auto i = static_cast<std::size_t>(ii);
                const Real hi = h[i];
                Real a[Dim] = {}, dui = 0;
                for (const std::uint32_t jj : list.neighbours(i)) {
                    const std::size_t j = jj;
                    Real dx[Dim], r2 = 0; // dx = x_i - x_j
                    for (int d = 0; d < Dim; ++d) {
                        dx[d] = box.minimumImage(x[d][i] - x[d][j], d);
                        r2 += dx[d] * dx[d];
                    }
                    const Real hj = h[j], hmax = hi > hj ? hi : hj;
                    if (!(r2 < kappa * kappa * hmax * hmax) || !(r2 > 0)) continue;
                    const Real r = std::sqrt(r2);
                    Real wi, dwi, wj, dwj;
                    K::evaluate(r, hi, wi, dwi);
                    K::evaluate(r, hj, wj, dwj);
                    Real nij[Dim], ul = 0, ur = 0; // n_ij = (x_j - x_i)/r: i on the left, j on the right
                    for (int d = 0; d < Dim; ++d) {
                        nij[d] = -dx[d] / r;
                        ul += v[d][i] * nij[d];
                        ur += v[d][j] * nij[d];
                    }
                    Real rl = rho[i], rr = rho[j], pl = pr[i], prr = pr[j];
                    if (second) {
                        // Half the step to the mid-point along -dx: s_i = grad q_i . (x_j - x_i)/2, the same from j
                        // back.
                        Real sRi = 0, sRj = 0, sPi = 0, sPj = 0, sUi = 0, sUj = 0;
                        for (int b = 0; b < Dim; ++b) {
                            const Real half = Real(-0.5) * dx[b];
                            sRi += gRho[i * Dim + b] * half;
                            sRj += gRho[j * Dim + b] * half;
                            sPi += gP[i * Dim + b] * half;
                            sPj += gP[j * Dim + b] * half;
                            for (int c = 0; c < Dim; ++c) {
                                sUi += nij[c] * gV[(i * Dim + c) * Dim + b] * half;
                                sUj += nij[c] * gV[(j * Dim + c) * Dim + b] * half;
                            }
                        }
                        const Real dR = Real(0.5) * (rr - rl), dP = Real(0.5) * (prr - pl), dU = Real(0.5) * (ur - ul);
                        rl += minmod(sRi, dR);
                        rr -= minmod(sRj, dR);
                        pl += minmod(sPi, dP);
                        prr -= minmod(sPj, dP);
                        const Real uli = ul + minmod(sUi, dU), urj = ur - minmod(sUj, dU);
                        ul = uli;
                        ur = urj;
                    }
                    double pStar, uStar;
                    starState(double(rl), double(ul), double(pl), double(rr), double(ur), double(prr), g, pStar, uStar);
                    // Bracket . rhat_ij with rhat = dx / r = -n_ij; (v_i - v*) . rhat = u* - v_i . n_ij.
                    const Real f = Real(pStar) * (q[i] * dwi + q[j] * dwj);
                    for (int d = 0; d < Dim; ++d)
                        a[d] -= m[j] * f * dx[d] / r;
                    Real vin = 0;
                    for (int d = 0; d < Dim; ++d)
                        vin += v[d][i] * nij[d];
                    dui += m[j] * f * (Real(uStar) - vin);
                }
                for (int d = 0; d < Dim; ++d)
                    acc[d][i] = a[d];
                du[i] = dui;
            },
            n >= kGasParallelFrom);
    });
}

template void GodunovForce::run<1, double>(const PassContext<1, double>&) const;
template void GodunovForce::run<2, double>(const PassContext<2, double>&) const;
template void GodunovForce::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
