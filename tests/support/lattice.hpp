#pragma once
// Regular (optionally jittered) lattices of particles for tests: a 2-D block nx x ny of spacing dx starting at the
// origin, or a 1-D row, with mass rho dx^d, h = hFactor dx and an initial density rho.
#include <cstdint>
#include <random>

#include "engine/simulation.hpp"

namespace sph::test {

inline Particles<2> lattice2d(int nx, int ny, double dx, double rho, double hFactor, double jitter = 0,
                              std::uint64_t seed = 7) {
    Particles<2> p(static_cast<std::size_t>(nx * ny));
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx);
    int i = 0;
    for (int a = 0; a < nx; ++a)
        for (int b = 0; b < ny; ++b, ++i) {
            p.data("position", 0)[i] = (a + 0.5) * dx + (jitter > 0 ? u(rng) : 0.0);
            p.data("position", 1)[i] = (b + 0.5) * dx + (jitter > 0 ? u(rng) : 0.0);
            p.data("mass")[i] = rho * dx * dx;
            p.data("smoothing_length")[i] = hFactor * dx;
            p.data("density")[i] = rho;
        }
    return p;
}

inline Particles<1> row1d(int n, double dx, double rho, double hFactor) {
    Particles<1> p(static_cast<std::size_t>(n));
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    for (int i = 0; i < n; ++i) {
        p.data("position")[i] = (i + 0.5) * dx;
        p.data("mass")[i] = rho * dx;
        p.data("smoothing_length")[i] = hFactor * dx;
        p.data("density")[i] = rho;
    }
    return p;
}

} // namespace sph::test
