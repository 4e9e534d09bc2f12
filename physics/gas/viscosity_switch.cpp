#include "physics/gas/viscosity_switch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "physics/describe.hpp"
#include "physics/gas/gradh_density.hpp"

namespace sph {

void ViscositySwitch::validate() const {
    if (!(alphaMin >= 0))
        throw InvalidArgument("viscosity_switch: alpha_min must be >= 0, got " + std::to_string(alphaMin));
    if (!(alphaMax > alphaMin))
        throw InvalidArgument("viscosity_switch: alpha_max must be > alpha_min = " + std::to_string(alphaMin) +
                              ", got " + std::to_string(alphaMax));
    if (!(decay > 0)) throw InvalidArgument("viscosity_switch: decay must be > 0 (0.1), got " + std::to_string(decay));
}

std::string ViscositySwitch::describe() const {
    return std::string(form == SwitchForm::MorrisMonaghan ? "form=morris_monaghan" : "form=cullen_dehnen") +
           ", alpha_min=" + formatNumber(alphaMin) + " alpha_max=" + formatNumber(alphaMax) +
           " decay=" + formatNumber(decay) + " balsara=" + describeFlag(balsara);
}

std::vector<FieldUse> ViscositySwitch::fields() const {
    std::vector<FieldUse> f = {{field::smoothing_length, FieldKind::Scalar, false},
                               {field::sound_speed, FieldKind::Scalar, false},
                               {field::velocity_divergence, FieldKind::Scalar, false},
                               {field::viscosity_alpha, FieldKind::Scalar, true},
                               rateOf(field::viscosity_alpha_rate, FieldKind::Scalar, field::viscosity_alpha)};
    if (form == SwitchForm::MorrisMonaghan) {
        f.push_back({field::velocity_curl, FieldKind::Scalar, false});
    } else {
        // The acceleration is the previous evaluation's: zero before the first.
        for (const auto& name : {field::mass, field::density, field::gradh_omega})
            f.push_back({name, FieldKind::Scalar, false});
        f.push_back({field::velocity, FieldKind::Vector, false});
        f.push_back(readOrZero(field::acceleration, FieldKind::Vector));
        f.push_back({field::viscosity_alpha_local, FieldKind::Scalar, true});
    }
    return f;
}

namespace {

// Morris & Monaghan (1997) with the Balsara limiter: dalpha/dt from div v and |curl v| of gradh_density.
template <int Dim, class Real>
void morrisMonaghan(const ViscositySwitch& s, Particles<Dim, Real>& p) {
    const Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict c = p.data(field::sound_speed);
    const Real* __restrict divv = p.data(field::velocity_divergence);
    const Real* __restrict curl = p.data(field::velocity_curl);
    Real* __restrict alpha = p.data(field::viscosity_alpha);
    Real* __restrict rate = p.data(field::viscosity_alpha_rate);
    const Real lo = Real(s.alphaMin), hi = Real(s.alphaMax), ell = Real(s.decay);
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    for (std::int64_t i = 0; i < n; ++i) {
        if (alpha[i] == 0) alpha[i] = hi; // not yet set: start as at a shock
        const Real compression = divv[i] < 0 ? -divv[i] : Real(0);
        Real limiter = 1;
        if (s.balsara) {
            const Real d = std::abs(divv[i]);
            limiter = d > 0 ? d / (d + curl[i] + Real(1e-4) * c[i] / h[i]) : Real(0);
        }
        rate[i] = -(alpha[i] - lo) * ell * c[i] / h[i] + limiter * compression * (hi - alpha[i]);
    }
}

// Cullen & Dehnen (2010): one walk over each particle's neighbours for V = grad v, grad a, R and v_sig, then
// alpha_loc and the rate towards it (viscosity_switch.hpp has the equations).
template <class K, int Dim, class Real>
void cullenDehnen(const ViscositySwitch& s, const PassContext<Dim, Real>& ctx) {
    auto& pm = ctx.particles;
    const auto& p = std::as_const(pm);
    const auto& list = ctx.neighbours;
    const auto& box = ctx.box;
    const auto x = p.positions();
    const auto v = p.vector(field::velocity);
    const auto a = p.vector(field::acceleration);
    const Real* __restrict m = p.data(field::mass);
    const Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict rho = p.data(field::density);
    const Real* __restrict omega = p.data(field::gradh_omega);
    const Real* __restrict c = p.data(field::sound_speed);
    const Real* __restrict divv = p.data(field::velocity_divergence);
    Real* __restrict alpha = pm.data(field::viscosity_alpha);
    Real* __restrict rate = pm.data(field::viscosity_alpha_rate);
    Real* __restrict local = pm.data(field::viscosity_alpha_local);
    const Real aMin = Real(s.alphaMin), aMax = Real(s.alphaMax), ell = Real(s.decay);
    const Real kappa = Real(K::kappa);
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    auto sign = [](Real q) { return q > 0 ? Real(1) : q < 0 ? Real(-1) : Real(0); };
    parallelForDynamic(
        0, n,
        [&](std::int64_t ii) {
            const auto i = static_cast<std::size_t>(ii);
            if (alpha[i] == 0) alpha[i] = aMax; // not yet set: start as at a shock
            const Real hi = h[i], support = kappa * hi;
            Real V[Dim][Dim] = {}, G[Dim][Dim] = {};
            Real w0, dw0;
            K::evaluate(Real(0), hi, w0, dw0);
            Real R = sign(divv[i]) * m[i] * w0, vsig = c[i];
            for (const std::uint32_t jj : list.neighbours(i)) {
                const std::size_t j = jj;
                Real dx[Dim], r2 = 0;
                for (int d = 0; d < Dim; ++d) {
                    dx[d] = box.minimumImage(x[d][i] - x[d][j], d);
                    r2 += dx[d] * dx[d];
                }
                if (!(r2 < support * support) || !(r2 > 0)) continue;
                const Real r = std::sqrt(r2);
                Real w, dw;
                K::evaluate(r, hi, w, dw);
                R += sign(divv[j]) * m[j] * w;
                Real wij = 0; // v_ij . rhat_ij
                for (int d = 0; d < Dim; ++d) {
                    dx[d] /= r;
                    wij += (v[d][i] - v[d][j]) * dx[d];
                }
                vsig = std::max(vsig, Real(0.5) * (c[i] + c[j]) - std::min(Real(0), wij));
                for (int e = 0; e < Dim; ++e)
                    for (int b = 0; b < Dim; ++b) {
                        V[e][b] += m[j] * (v[e][i] - v[e][j]) * dx[b] * dw;
                        G[e][b] += m[j] * (a[e][i] - a[e][j]) * dx[b] * dw;
                    }
            }
            const Real scale = -1 / (omega[i] * rho[i]);
            Real div = 0, diva = 0, trVV = 0;
            for (int e = 0; e < Dim; ++e)
                for (int b = 0; b < Dim; ++b) {
                    V[e][b] *= scale;
                    G[e][b] *= scale;
                }
            for (int e = 0; e < Dim; ++e) {
                div += V[e][e];
                diva += G[e][e];
                for (int b = 0; b < Dim; ++b)
                    trVV += V[e][b] * V[b][e];
            }
            Real shear2 = 0; // tr(S S^T), S = (V + V^T)/2 - div/Dim I
            for (int e = 0; e < Dim; ++e)
                for (int b = 0; b < Dim; ++b) {
                    const Real sab = Real(0.5) * (V[e][b] + V[b][e]) - (e == b ? div / Dim : Real(0));
                    shear2 += sab * sab;
                }
            R /= rho[i];
            const Real oneMinusR = 1 - R, q4 = oneMinusR * oneMinusR * oneMinusR * oneMinusR;
            const Real num = (2 * q4 * div) * (2 * q4 * div);
            const Real xi = shear2 > 0 ? num / (num + shear2) : Real(1);
            const Real A = xi * std::max(-(diva - trVV), Real(0));
            const Real H2A = support * support * A;
            const Real den = vsig * vsig + H2A; // 0 only for a particle at rest with c = 0
            const Real loc = std::max(aMin, den > 0 ? aMax * H2A / den : Real(0));
            local[i] = loc;
            rate[i] = alpha[i] < loc ? (loc - alpha[i]) * vsig / hi : -(alpha[i] - loc) * 2 * ell * vsig / support;
        },
        n >= kGasParallelFrom);
}

} // namespace

template <int Dim, class Real>
void ViscositySwitch::run(const PassContext<Dim, Real>& ctx) const {
    if (form == SwitchForm::MorrisMonaghan) {
        morrisMonaghan(*this, ctx.particles);
        return;
    }
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) { cullenDehnen<decltype(kernel)>(*this, ctx); });
}

template void ViscositySwitch::run<1, double>(const PassContext<1, double>&) const;
template void ViscositySwitch::run<2, double>(const PassContext<2, double>&) const;
template void ViscositySwitch::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
