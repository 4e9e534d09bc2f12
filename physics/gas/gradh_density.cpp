#include "physics/gas/gradh_density.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "physics/describe.hpp"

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

namespace {

// rho(h) = sum_j m_j W(r_j, h) and its derivative sum_j m_j dW/dh, dW/dh = -(d W + r dW/dr) / h (W = h^-d f(r/h)),
// the division by h taken once for the sum. dw receives each dW/dr(r_j, h), for div v and curl v at the solution.
template <class K, int Dim, class Real>
void densityAt(Real h, Real mi, std::size_t count, const Real* __restrict r, const Real* __restrict m,
               Real* __restrict dw, Real& rho, Real& drho) {
    Real w0, dw0;
    K::evaluate(Real(0), h, w0, dw0);
    Real sum = mi * w0, sumH = mi * Dim * w0;
    for (std::size_t k = 0; k < count; ++k) {
        Real w, dwk;
        K::evaluate(r[k], h, w, dwk);
        sum += m[k] * w;
        sumH += m[k] * (Dim * w + r[k] * dwk);
        dw[k] = dwk;
    }
    rho = sum;
    drho = -sumH / h;
}

} // namespace

template <int Dim, class Real>
void GradhDensity::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const auto& list = ctx.neighbours;
    const auto x = std::as_const(p).positions();
    const auto v = std::as_const(p).vector(field::velocity);
    const Real* __restrict m = p.data(field::mass);
    Real* __restrict h = p.data(field::smoothing_length);
    Real* __restrict rho = p.data(field::density);
    Real* __restrict omega = p.data(field::gradh_omega);
    Real* __restrict divv = p.data(field::velocity_divergence);
    Real* __restrict curl = p.data(field::velocity_curl);
    const auto& box = ctx.box;
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    const Real etaD = Real(std::pow(eta, Dim));
    const Real tol = Real(tolerance);
    const Real grow = Real(searchScale);
    std::int64_t failed = -1;
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        struct Row {
            std::vector<Real> r, mj, dwj; // per row: r_ij, m_j, dW/dr(r_ij, h_i) of the last evaluation
        };
        parallelForDynamicWith(
            0, n, [] { return Row{}; },
            [&](std::int64_t ii, Row& buf) {
                auto& [r, mj, dwj] = buf;
                const auto i = static_cast<std::size_t>(ii);
                const auto row = list.neighbours(i);
                if (r.size() < row.size()) { // the buffers only grow: entries [0, row.size()) are read
                    r.resize(row.size());
                    mj.resize(row.size());
                    dwj.resize(row.size());
                }
                for (std::size_t k = 0; k < row.size(); ++k) {
                    Real r2 = 0;
                    for (int d = 0; d < Dim; ++d) {
                        const Real dx = box.minimumImage(x[d][i] - x[d][row[k]], d);
                        r2 += dx * dx;
                    }
                    r[k] = std::sqrt(r2);
                    mj[k] = m[row[k]];
                }
                const Real hCover = grow * h[i]; // the list holds every neighbour within kappa hCover
                Real hi = h[i], rhoi = 0, drho = 0;
                bool converged = false;
                for (int it = 0; it < maxIterations; ++it) {
                    densityAt<K, Dim>(hi, m[i], row.size(), r.data(), mj.data(), dwj.data(), rhoi, drho);
                    Real hd = hi;
                    for (int d = 1; d < Dim; ++d)
                        hd *= hi;
                    const Real target = m[i] * etaD / hd;
                    const Real f = rhoi - target, fp = drho + Dim * target / hi;
                    // Newton-Raphson, each step kept within a factor 1.5 (and a plain halving/growth if f' <= 0).
                    Real hn = fp > 0 ? hi - f / fp : (f > 0 ? Real(0.8) * hi : Real(1.2) * hi);
                    hn = std::min(std::max(hn, Real(0.5) * hi), Real(1.5) * hi);
                    // Converged: keep this h, whose rho and its derivative are at hand. At the list's edge: stop
                    // there, and grow on in the next evaluation.
                    if (std::abs(hn - hi) < tol * hi || (hn >= hCover && hi == hCover)) {
                        converged = true;
                        break;
                    }
                    hi = std::min(hn, hCover);
                }
                if (!converged) {
#pragma omp critical(gradh_failed)
                    if (failed < 0 || ii < failed) failed = ii;
                    return;
                }
                h[i] = hi;
                rho[i] = rhoi;
                omega[i] = 1 + hi / (Dim * rhoi) * drho;
                // div v and curl v with grad_i W(h_i) (dW/dr of the accepted h, kept by densityAt) and the grad-h
                // factor (Price 2012).
                Real dv = 0, c[3] = {0, 0, 0};
                for (std::size_t k = 0; k < row.size(); ++k) {
                    const std::size_t j = row[k];
                    if (!(r[k] > 0)) continue;
                    const Real dw = dwj[k];
                    Real dx[Dim], vij[Dim];
                    for (int d = 0; d < Dim; ++d) {
                        const Real dxd = box.minimumImage(x[d][i] - x[d][j], d);
                        // In 1-D r = |dx| exactly (sqrt(dx^2) is correctly rounded): the unit vector is the sign.
                        dx[d] = Dim == 1 ? std::copysign(Real(1), dxd) : dxd / r[k];
                        vij[d] = v[d][i] - v[d][j];
                        dv += mj[k] * vij[d] * dx[d] * dw;
                    }
                    if constexpr (Dim == 2) c[2] += mj[k] * (vij[0] * dx[1] - vij[1] * dx[0]) * dw;
                    if constexpr (Dim == 3)
                        for (int d = 0; d < 3; ++d)
                            c[d] +=
                                mj[k] * (vij[(d + 1) % 3] * dx[(d + 2) % 3] - vij[(d + 2) % 3] * dx[(d + 1) % 3]) * dw;
                }
                const Real scale = -1 / (omega[i] * rhoi);
                divv[i] = scale * dv;
                curl[i] = std::abs(scale) * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            },
            n >= kGasParallelFrom);
    });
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
