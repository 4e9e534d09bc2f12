#pragma once
// The Liu & Liu (2003, sec. 6.2?) shock tube and the standard Sod tube as C++ setups, shared by the physics tests.
#include <cmath>
#include <vector>

#include "engine/simulation.hpp"
#include "verification/exact_riemann.hpp"

namespace sph::test {

struct TubeSide {
    int count;
    double spacing;
    double first; // position of the first particle
    double rho, e;
};

/// Fixed boundary particles continuing each lattice beyond the tube's ends, covering the kernel support 2h, so the
/// ends act as closed walls instead of free edges (whose density deficiency would send rarefactions inwards).
inline int wallCount(double spacing, double h) {
    return static_cast<int>(std::ceil(2 * h / spacing)) + 1;
}

/// Equal-mass particles on two lattices; h fixed; summation density, ideal gas, symmetric momentum and energy with
/// Monaghan viscosity alpha = beta = 1 (Liu & Liu's shock tube set-up).
inline SimulationSetup<1> tubeSetup(const TubeSide& left, const TubeSide& right, double mass, double h, double dt,
                                    IntegratorType integrator = IntegratorType::LeapFrog, bool walls = true) {
    SimulationSetup<1> s;
    s.scene = "shock_tube";
    const int n = left.count + right.count;
    const int wl = walls ? wallCount(left.spacing, h) : 0, wr = walls ? wallCount(right.spacing, h) : 0;
    s.particles = Particles<1>(static_cast<std::size_t>(n + wl + wr));
    s.boundaryCount = static_cast<std::size_t>(wl + wr);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density", "internal_energy"})
        p.addField(f, FieldKind::Scalar);
    auto set = [&](int i, double x, const TubeSide& side) {
        p.data("position")[i] = x;
        p.data("mass")[i] = mass;
        p.data("smoothing_length")[i] = h;
        p.data("density")[i] = side.rho;
        p.data("internal_energy")[i] = side.e;
    };
    for (int i = 0; i < n; ++i) {
        const bool l = i < left.count;
        const TubeSide& side = l ? left : right;
        const int k = l ? i : i - left.count;
        set(i, side.first + k * side.spacing, side);
    }
    for (int k = 1; k <= wl; ++k)
        set(n + k - 1, left.first - k * left.spacing, left);
    const double lastRight = right.first + (right.count - 1) * right.spacing;
    for (int k = 1; k <= wr; ++k)
        set(n + wl + k - 1, lastRight + k * right.spacing, right);
    ArtificialViscosity av{1.0, 1.0, 0.1};
    s.passes = {SummationDensity{}, EquationOfState{EosType::IdealGas, 1.4},
                Momentum{PressureForm::Symmetric, av, 0.0, {0, 0, 0}},
                Energy{PressureForm::Symmetric, av, 0.0, std::nullopt}};
    s.integrator = integrator;
    s.timestep.dt = dt;
    return s;
}

/// Liu & Liu: 400 particles: 320 on [-0.6, 0] at dx = 0.001875 and 80 on (0, 0.6] at dx = 0.0075, mass 0.001875.
inline SimulationSetup<1> liuTube(double dt = 0.005, IntegratorType integrator = IntegratorType::LeapFrog,
                                  bool walls = true) {
    return tubeSetup({320, 0.001875, -0.6, 1.0, 2.5}, {80, 0.0075, 0.0075, 0.25, 1.795}, 0.001875, 0.015, dt,
                     integrator, walls);
}

/// Sod (1, 0, 1 | 0.125, 0, 0.1) with 400 equal-mass particles: 356 left at dx = 0.001875 and 44 right at 8 dx
/// (density ratio 8), cell-centred about x = 0 (the tube spans [-0.6675, 0.66]); h = 2 x the right spacing;
/// e = p / (0.4 rho).
inline SimulationSetup<1> sodTube(double dt = 0.0025) {
    const double dxl = 0.001875, dxr = 8 * dxl;
    return tubeSetup({356, dxl, -355.5 * dxl, 1.0, 2.5}, {44, dxr, 0.5 * dxr, 0.125, 2.0}, dxl, 2 * dxr, dt);
}

/// Mean |f - f_exact| over particles with lo < x < hi.
template <class F>
double meanAbsError(const Simulation<1>& sim, double lo, double hi, F&& exactAndValue) {
    const auto& p = sim.particles();
    double sum = 0;
    int count = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.data("position")[i];
        if (x <= lo || x >= hi) continue;
        sum += std::abs(exactAndValue(i, x));
        ++count;
    }
    return count ? sum / count : 0;
}

} // namespace sph::test
