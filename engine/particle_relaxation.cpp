#include "engine/particle_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/fields.hpp"
#include "search/neighbour_search.hpp"

namespace sph {

void RelaxationSettings::validate() const {
    if (steps < 1)
        throw InvalidArgument("relaxation.steps = " + std::to_string(steps) + " must be >= 1 (the most iterations)");
    if (!(coefficient > 0 && coefficient <= 0.5))
        throw InvalidArgument("relaxation.coefficient = " + std::to_string(coefficient) +
                              " must be in (0, 0.5]: the shift per iteration in units of h^2 grad C (0.1 is safe)");
    if (!(tolerance >= 0 && std::isfinite(tolerance)))
        throw InvalidArgument("relaxation.tolerance = " + std::to_string(tolerance) +
                              " must be >= 0 and finite: the root-mean-square of the kernel sum's error to stop at");
}

template <int Dim>
RelaxationReport relaxParticles(Particles<Dim>& particles, std::span<const char> movable, const Box<Dim>& box,
                                KernelType kernel, HSymmetrisation hsym, const RelaxationSettings& settings,
                                const std::function<void(double)>& onProgress) {
    settings.validate();
    const std::size_t n = particles.size();
    if (movable.size() != n)
        throw InvalidArgument("relaxParticles: " + std::to_string(movable.size()) + " movable flags for " +
                              std::to_string(n) + " particles");
    const auto& cp = std::as_const(particles);
    const double* m = cp.data(field::mass);
    const double* rho = cp.data(field::density);
    const double* h = cp.data(field::smoothing_length);
    const auto x = particles.positions();
    std::size_t moving = 0;
    for (const char f : movable)
        moving += f != 0;
    RelaxationReport report;
    if (moving == 0) return report;

    std::vector<double> volume(n), radius(n), c(n), grad(Dim * n), shifted(Dim * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        volume[i] = m[i] / rho[i];
    const double kappa = visitKernel<Dim>(kernel, [](auto k) { return double(decltype(k)::kappa); });
    for (std::size_t i = 0; i < n; ++i)
        radius[i] = kappa * h[i];
    NeighbourSearch<Dim> search(SearchType::SortedCells);
    NeighbourList list;

    // C_i = sum_j V_j W_ij (self included) and grad C_i; returns the root-mean-square of C_i - 1 over the movers.
    auto kernelSum = [&]() {
        search.build(PointSet<Dim, double>::of(particles, radius), box);
        search.neighbours(list, ListKind::Full);
        visitKernel<Dim>(kernel, [&](auto k) {
            using K = decltype(k);
            struct Acc {
                double c = 0, g[Dim] = {};
            };
            struct Body {
                const double* v;
                const double* h;
                double* c;
                double* grad;
                Acc begin(std::size_t) const { return {}; }
                void pair(std::size_t, std::size_t j, const PairGeometry<Dim, double>& geo, Acc& a) const {
                    a.c += v[j] * geo.w;
                    for (int d = 0; d < Dim; ++d)
                        a.g[d] += v[j] * geo.gradW[d];
                }
                void end(std::size_t i, const Acc& a) const {
                    c[i] = a.c + v[i] * K::W(0.0, h[i]);
                    for (int d = 0; d < Dim; ++d)
                        grad[Dim * i + static_cast<std::size_t>(d)] = a.g[d];
                }
            } body{volume.data(), h, c.data(), grad.data()};
            const PairLoopInput<Dim, double> in{n, cp.positions(), h, &list, &box};
            runPairLoop<K>(hsym, in, body);
        });
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (movable[i]) sum += (c[i] - 1) * (c[i] - 1);
        return std::sqrt(sum / static_cast<double>(moving));
    };

    report.initialError = report.finalError = kernelSum();
    while (report.steps < settings.steps && report.finalError > settings.tolerance) {
        for (std::size_t i = 0; i < n; ++i) {
            if (!movable[i]) continue;
            double s[Dim], len2 = 0;
            for (int d = 0; d < Dim; ++d) {
                s[d] = -settings.coefficient * h[i] * h[i] * grad[Dim * i + static_cast<std::size_t>(d)];
                len2 += s[d] * s[d];
            }
            // A safety cap for a badly overlapping start (two particles on one spot): at most 0.2 h per iteration.
            const double cap = 0.2 * h[i], scale = len2 > cap * cap ? cap / std::sqrt(len2) : 1.0;
            for (int d = 0; d < Dim; ++d) {
                const double step = scale * s[d];
                double y = box.wrap(x[d][i] + step, d);
                if (!box.periodic[d]) y = std::clamp(y, box.lo[d], box.hi[d]);
                if (!std::isfinite(y))
                    throw InvalidState("relaxation: particle " + std::to_string(i) + " reached x[" + std::to_string(d) +
                                       "] = " + std::to_string(y) +
                                       " (its volume m/rho or smoothing length is not finite)");
                x[d][i] = y;
                shifted[Dim * i + static_cast<std::size_t>(d)] += step;
            }
        }
        ++report.steps;
        report.finalError = kernelSum();
        if (onProgress) onProgress(static_cast<double>(report.steps) / settings.steps);
    }
    for (std::size_t i = 0; i < n; ++i) {
        double len2 = 0;
        for (int d = 0; d < Dim; ++d)
            len2 += shifted[Dim * i + static_cast<std::size_t>(d)] * shifted[Dim * i + static_cast<std::size_t>(d)];
        report.largestShift = std::max(report.largestShift, std::sqrt(len2) / h[i]);
    }
    return report;
}

template RelaxationReport relaxParticles<1>(Particles<1>&, std::span<const char>, const Box<1>&, KernelType,
                                            HSymmetrisation, const RelaxationSettings&,
                                            const std::function<void(double)>&);
template RelaxationReport relaxParticles<2>(Particles<2>&, std::span<const char>, const Box<2>&, KernelType,
                                            HSymmetrisation, const RelaxationSettings&,
                                            const std::function<void(double)>&);
template RelaxationReport relaxParticles<3>(Particles<3>&, std::span<const char>, const Box<3>&, KernelType,
                                            HSymmetrisation, const RelaxationSettings&,
                                            const std::function<void(double)>&);

} // namespace sph
