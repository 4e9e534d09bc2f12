/// @file
/// @brief The particles of one [[particles]] block: positions, then mass, density, velocity, energy and h as the block
/// asks (the hydrostatic density, a Taylor-Green field, an energy deposit).
#include "scenes/scene_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "kernels/cubic_spline.hpp"
#include "scenes/scene_messages.hpp"

namespace sph::scene_detail {

namespace {

// SplitMix64 (Steele, Lea & Flood 2014): a tiny, portable generator, so a seed gives the same particles everywhere.
struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; } // [0, 1)
};

// The Taylor-Green vortex (Taylor & Green 1937) of the square block, k = 2 pi n / L, coordinates from lo:
//   u = -U cos(kx) sin(ky),  v = U sin(kx) cos(ky),  p = -rho0 U^2 / 4 (cos 2kx + cos 2ky)
// (the pressure balancing u . grad u = -grad p / rho0: low at the vortex centres, high at the stagnation points),
// added to the block's velocity; with pressureC0 > 0 the pressure is set through the density and mass,
// rho = rho0 + p / c0^2 (the weakly compressible EOS to first order).
void taylorGreen(const Block& b, const VelocityField& f, double x, double y, double& u, double& v, double& m,
                 double& rho) {
    const double k = 2 * std::numbers::pi * f.wavenumber / (b.hi[0] - b.lo[0]);
    const double kx = k * (x - b.lo[0]), ky = k * (y - b.lo[1]);
    u += -f.amplitude * std::cos(kx) * std::sin(ky);
    v += f.amplitude * std::sin(kx) * std::cos(ky);
    if (f.pressureC0 > 0) {
        const double p = -b.density * f.amplitude * f.amplitude / 4 * (std::cos(2 * kx) + std::cos(2 * ky));
        rho = b.density + p / (f.pressureC0 * f.pressureC0);
        m *= rho / b.density;
    }
}

// Adds e_i += E w_i / sum_j m_j w_j over the block's particles, w_i = W_cubic(|x_i - centre|) of support `radius`,
// so that sum_i m_i (added e_i) = E. Distances are not wrapped across periodic axes.
template <int Dim>
void depositEnergy(const Block& b, const EnergyDeposit& d, Particles<Dim>& p, std::size_t first) {
    const auto x = p.positions();
    const double* m = p.data(field::mass);
    double* e = p.data(field::internal_energy);
    const double h = d.radius / CubicSpline<Dim>::kappa;
    std::vector<double> w(static_cast<std::size_t>(b.total));
    double sum = 0;
    for (std::size_t q = 0; q < w.size(); ++q) {
        double r2 = 0;
        for (int a = 0; a < Dim; ++a)
            r2 += (x[a][first + q] - d.centre[static_cast<std::size_t>(a)]) *
                  (x[a][first + q] - d.centre[static_cast<std::size_t>(a)]);
        w[q] = CubicSpline<Dim>::W(std::sqrt(r2), h);
        sum += m[first + q] * w[q];
    }
    if (!(sum > 0))
        throw InvalidArgument(b.path + ".energy_deposit.radius = " + formatExact(d.radius) +
                              ": no particle of the block lies within it of the centre; make it a few spacings");
    for (std::size_t q = 0; q < w.size(); ++q)
        e[first + q] += d.energy * w[q] / sum;
}

// The density of a fluid at rest under gravity g below the block's top face: the fluid's law at the head
// g . x - min_c g . c over the corners c of the block's bounding box (the face farthest against g); for the Tait law
// p = rho0 g h, rho = rho0 (1 + p / B)^(1/gamma).
struct Hydrostatic {
    const std::function<double(double)>* densityAtHead = nullptr;
    double top = 0;
    std::array<double, 3> g{0, 0, 0};
    double density(const double* x, int dim) const {
        double gx = 0;
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            gx += g[d] * x[d];
        return (*densityAtHead)(gx - top);
    }
};

// Blocks from this many particles are generated on every thread (below, a team costs more than the loop).
constexpr std::int64_t kParallelFrom = 32768;

// Calls emit(k) for the kept points of lattice row r (the points along axis 0 at the row's coordinates q[1..] of the
// other axes), in order: a whole row, or a container's row through its inside (the points before its lo face and after
// its hi face, found by bisection), or keepPoint on every point (a union of boxes, an annulus). The positions are
// forLattice's expression, so the same bits.
template <int Dim, class F>
void keptInRow(const Block& b, const double* q, F&& emit) {
    const std::int64_t n = b.cells[0];
    auto x0 = [&](std::int64_t k) { return b.lo[0] + (static_cast<double>(k) + b.offset) * b.spacing; };
    if (b.container) {
        const Container& c = *b.container;
        bool inside = true; // the row crosses the inside
        for (std::size_t d = 1; d < static_cast<std::size_t>(Dim); ++d)
            inside = inside && !(q[d] < c.lo[d] || q[d] > c.hi[d]);
        if (inside) {
            auto firstWhere = [&](auto pred) { // the smallest k with pred(x0(k)), n if none (pred is monotone in k)
                std::int64_t lo = 0, hi = n;
                while (lo < hi) {
                    const std::int64_t mid = lo + (hi - lo) / 2;
                    if (pred(x0(mid)))
                        hi = mid;
                    else
                        lo = mid + 1;
                }
                return lo;
            };
            const std::int64_t a = firstWhere([&](double x) { return !(x < c.lo[0]); });
            const std::int64_t e = firstWhere([&](double x) { return x > c.hi[0]; });
            for (std::int64_t k = 0; k < a; ++k)
                emit(k, x0(k));
            for (std::int64_t k = std::max(a, e); k < n; ++k)
                emit(k, x0(k));
            return;
        }
    } else if (!b.boxes.empty() || b.annulus) {
        double p[3] = {0, q[1], q[2]};
        for (std::int64_t k = 0; k < n; ++k) {
            p[0] = x0(k);
            if (keepPoint(b, p, Dim)) emit(k, p[0]);
        }
        return;
    }
    for (std::int64_t k = 0; k < n; ++k)
        emit(k, x0(k));
}

// The kept lattice points of block b into x[.][first ...] in forLattice's order (axis 0 fastest), in parallel and in
// time linear in the particles: the rows are counted, their starts summed, then filled.
template <int Dim>
void fillLattice(const Block& b, const std::array<double*, Dim>& x, std::size_t first) {
    std::int64_t rows = 1;
    for (std::size_t d = 1; d < static_cast<std::size_t>(Dim); ++d)
        rows *= b.cells[d];
    auto coords = [&](std::int64_t r, double* q) { // the row's coordinates on axes 1.. (axis 1 fastest)
        for (std::size_t d = 1; d < static_cast<std::size_t>(Dim); ++d) {
            q[d] = b.lo[d] + (static_cast<double>(r % b.cells[d]) + b.offset) * b.spacing;
            r /= b.cells[d];
        }
    };
    std::vector<std::int64_t> start(static_cast<std::size_t>(rows) + 1, 0);
    const bool parallel = b.total >= kParallelFrom;
#pragma omp parallel for schedule(static) if (parallel)
    for (std::int64_t r = 0; r < rows; ++r) {
        double q[3] = {0, 0, 0};
        coords(r, q);
        std::int64_t count = 0;
        keptInRow<Dim>(b, q, [&](std::int64_t, double) { ++count; });
        start[static_cast<std::size_t>(r) + 1] = count;
    }
    for (std::size_t r = 0; r < static_cast<std::size_t>(rows); ++r)
        start[r + 1] += start[r];
#pragma omp parallel for schedule(static) if (parallel)
    for (std::int64_t r = 0; r < rows; ++r) {
        double q[3] = {0, 0, 0};
        coords(r, q);
        std::size_t i = first + static_cast<std::size_t>(start[static_cast<std::size_t>(r)]);
        keptInRow<Dim>(b, q, [&](std::int64_t, double x0) {
            x[0][i] = x0;
            for (std::size_t d = 1; d < static_cast<std::size_t>(Dim); ++d)
                x[d][i] = q[d];
            ++i;
        });
    }
}

} // namespace

template <int Dim>
void generate(const Block& b, std::size_t blockIndex, Particles<Dim>& p, std::size_t first, bool energy,
              const std::array<double, 3>& gravity, const std::optional<FluidLaw>& fluid, bool place) {
    SplitMix64 rng{b.seed ^ (0xD1B54A32D192ED03ull * (blockIndex + 1))};
    auto x = p.positions();
    auto v = p.vector(field::velocity);
    double* m = p.data(field::mass);
    double* rho = p.data(field::density);
    double* h = p.data(field::smoothing_length);
    double* e = energy ? p.data(field::internal_energy) : nullptr;
    Hydrostatic hs;
    if (b.hydrostatic) {
        hs.densityAtHead = &fluid->densityAtHead;
        hs.g = gravity;
        hs.top = kInf;
        for (int c = 0; c < (1 << Dim); ++c) {
            double gc = 0;
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d)
                gc += gravity[d] * ((c >> d) & 1 ? b.hi[d] : b.lo[d]);
            hs.top = std::min(hs.top, gc);
        }
    }
    if (!b.random && place) fillLattice<Dim>(b, x, first); // the kept lattice points, in order, into the store
    // The fields, on every thread unless random numbers are drawn (one stream per block, in order).
    const bool draws = place && (b.random || b.jitter > 0);
#pragma omp parallel for schedule(static) if (!draws && b.total >= kParallelFrom)
    for (std::int64_t q = 0; q < b.total; ++q) {
        const std::size_t i = first + static_cast<std::size_t>(q);
        for (int d = 0; d < Dim; ++d) {
            const auto dd = static_cast<std::size_t>(d);
            if (!place) break; // the fields only, at the positions already there (after a relaxation)
            if (b.random)
                x[d][i] = b.lo[dd] + rng.uniform() * (b.hi[dd] - b.lo[dd]);
            else if (b.jitter > 0)
                x[d][i] += b.jitter * b.spacing * (2 * rng.uniform() - 1);
        }
        m[i] = *b.mass;
        rho[i] = b.density;
        if (b.hydrostatic) {
            double xi[3] = {0, 0, 0};
            for (int d = 0; d < Dim; ++d)
                xi[d] = x[d][i];
            rho[i] = hs.density(xi, Dim);
        }
        h[i] = *b.h;
        if (e) e[i] = b.internalEnergy.value_or(0.0);
        double phase = 0, norm = 0;
        if (b.perturbation)
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
                phase += b.perturbation->mode[d] * (x[static_cast<int>(d)][i] - b.lo[d]) / (b.hi[d] - b.lo[d]);
                norm += b.perturbation->mode[d] * b.perturbation->mode[d];
            }
        const std::vector<double>* faceV[6] = {}; // the moving faces this wall particle lies beyond
        std::size_t beyond = 0;
        if (b.container && !b.container->faceVelocity.empty())
            for (std::size_t f = 0; f < 2 * static_cast<std::size_t>(Dim); ++f) {
                const double xf = x[static_cast<int>(f / 2)][i];
                const bool out = f % 2 ? xf > b.container->hi[f / 2] : xf < b.container->lo[f / 2];
                if (out && !b.container->faceVelocity[f].empty()) faceV[beyond++] = &b.container->faceVelocity[f];
            }
        for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
            double vd = b.velocity[d];
            if (beyond > 0) {
                vd = 0;
                for (std::size_t k = 0; k < beyond; ++k)
                    vd += (*faceV[k])[d] / static_cast<double>(beyond);
            }
            if (b.perturbation)
                vd += b.perturbation->amplitude * b.perturbation->mode[d] / std::sqrt(norm) *
                      std::sin(2 * std::numbers::pi * phase);
            v[static_cast<int>(d)][i] = vd;
        }
        if constexpr (Dim == 2)
            if (b.velocityField) taylorGreen(b, *b.velocityField, x[0][i], x[1][i], v[0][i], v[1][i], m[i], rho[i]);
    }
    if (b.energyDeposit) depositEnergy<Dim>(b, *b.energyDeposit, p, first);
}

template void generate<1>(const Block&, std::size_t, Particles<1>&, std::size_t, bool, const std::array<double, 3>&,
                          const std::optional<FluidLaw>&, bool);
template void generate<2>(const Block&, std::size_t, Particles<2>&, std::size_t, bool, const std::array<double, 3>&,
                          const std::optional<FluidLaw>&, bool);
template void generate<3>(const Block&, std::size_t, Particles<3>&, std::size_t, bool, const std::array<double, 3>&,
                          const std::optional<FluidLaw>&, bool);

} // namespace sph::scene_detail
