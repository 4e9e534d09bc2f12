#pragma once
// 1-D Riemann problems (Sod, Toro's tests) as equal-mass particle set-ups for the gas-dynamics schemes
// (physics/gradh_density, gas_force, viscosity_switch), shared by tests/verification/gas_dynamics_test.cpp and
// bench/gas_bench.cpp.
#include <cmath>
#include <optional>

#include "engine/simulation.hpp"
#include "verification/exact_riemann.hpp"

namespace sph::test {

/// Which pieces of the modern scheme are on (grad-h density and the grad-h force are always used).
struct GasScheme {
    double alpha = 1.0;        ///< constant viscosity (without the switch)
    double conductivity = 0.0; ///< alpha_u (0: off)
    bool viscositySwitch = false;
    SwitchForm switchForm = SwitchForm::MorrisMonaghan; ///< of the switch, when on
    int godunov = 0; ///< 1 or 2: Godunov SPH of that order (godunov_force) instead of gas_force and the switch
    bool pressureEnergy = false; ///< the pressure-energy form (smoothed_pressure instead of equation_of_state)
    double alphaMin = 0.1;
    double eta = 1.2;
    IntegratorType integrator = IntegratorType::VelocityVerlet;
    double cfl = 0.3;
};

inline std::vector<Pass> gasPasses(const GasScheme& s, double gamma) {
    GradhDensity density;
    density.eta = s.eta;
    GasForce force;
    force.alpha = s.alpha;
    force.conductivity = s.conductivity;
    std::vector<Pass> passes{density};
    if (s.godunov > 0) {
        GodunovForce godunov;
        godunov.gamma = gamma;
        godunov.order = s.godunov;
        passes.push_back(EquationOfState{EosType::IdealGas, gamma});
        passes.push_back(godunov);
        return passes;
    }
    if (s.pressureEnergy) {
        passes.push_back(SmoothedPressure{gamma});
        force.formulation = GasFormulation::PressureEnergy;
        force.gamma = gamma;
    } else {
        passes.push_back(EquationOfState{EosType::IdealGas, gamma});
    }
    if (s.viscositySwitch) {
        ViscositySwitch sw;
        sw.alphaMin = s.alphaMin;
        sw.form = s.switchForm;
        passes.push_back(sw);
        force.alphaFromSwitch = true;
    }
    passes.push_back(force);
    return passes;
}

/// A tube [xl, 0] | (0, xr] with nLeft and nRight equal-mass particles (the spacing ratio is the density ratio),
/// cell-centred, h = eta dx. walls: fixed boundary particles continue each lattice beyond the ends (closed ends
/// for Sod); otherwise the ends are free (flows leaving or entering: Toro's tests on a tube long enough that the
/// edge disturbances do not reach the compared region).
inline SimulationSetup<1> gasTube(const GasState& L, const GasState& R, double xl, double xr, int nLeft, int nRight,
                                  const GasScheme& scheme, bool walls, double gamma = 1.4) {
    SimulationSetup<1> s;
    s.scene = "gas_tube";
    const double dxl = -xl / nLeft, dxr = xr / nRight;
    const double mass = L.rho * dxl;
    const int wall = walls ? static_cast<int>(std::ceil(2 * 2 * scheme.eta * GradhDensity::searchScale)) + 1 : 0;
    const int n = nLeft + nRight;
    s.particles = Particles<1>(static_cast<std::size_t>(n + 2 * wall));
    s.boundaryCount = static_cast<std::size_t>(2 * wall);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "internal_energy"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    auto set = [&](int i, double x, double dx, const GasState& side) {
        p.data("position")[i] = x;
        p.data("mass")[i] = mass;
        p.data("smoothing_length")[i] = scheme.eta * dx;
        p.data("velocity")[i] = side.u;
        p.data("internal_energy")[i] = side.p / ((gamma - 1) * side.rho);
    };
    for (int k = 0; k < nLeft; ++k)
        set(k, xl + (k + 0.5) * dxl, dxl, L);
    for (int k = 0; k < nRight; ++k)
        set(nLeft + k, (k + 0.5) * dxr, dxr, R);
    for (int k = 0; k < wall; ++k) {
        set(n + k, xl - (k + 0.5) * dxl, dxl, L);
        set(n + wall + k, xr + (k + 0.5) * dxr, dxr, R);
    }
    s.passes = gasPasses(scheme, gamma);
    // A Verlet list (skin 0.1 x the largest support): the same neighbours each step, the candidates rebuilt only
    // when the particles have moved far enough (20 % fewer instructions over the Sod run than a rebuild per step).
    s.search = SearchType::VerletList;
    s.integrator = scheme.integrator;
    s.timestep.mode = TimeStepMode::Adaptive;
    s.timestep.cfl = scheme.cfl;
    s.timestep.dt = 1e-4;
    return s;
}

/// Standard Sod: (1, 0, 1) | (0.125, 0, 0.1) on [-0.5, 0.5], 8 n particles on the left and n on the right
/// (n = 80: the 640 + 80 = 720), closed by walls.
inline SimulationSetup<1> sodGas(int nRight, const GasScheme& scheme) {
    return gasTube({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, -0.5, 0.5, 8 * nRight, nRight, scheme, true);
}

/// Runs to exactly `end` (the last step shortened to land on it).
inline void runTo(Simulation<1>& sim, double end) {
    while (sim.time() < end - 1e-12)
        sim.step(end - sim.time());
}

struct GasErrors {
    double rho = 0, u = 0, p = 0;
    double minRho = 1e300, minP = 1e300;
};

/// Mean |f - f_exact| over the moving particles with lo < x < hi (and the smallest density and pressure anywhere).
inline GasErrors gasErrors(Simulation<1>& sim, const ExactRiemann& exact, double lo, double hi, double x0 = 0) {
    sim.synchronise();
    const auto& p = sim.particles();
    GasErrors e;
    int count = 0;
    for (std::size_t i = 0; i + sim.setup().boundaryCount < p.size(); ++i) {
        e.minRho = std::min(e.minRho, p.data("density")[i]);
        e.minP = std::min(e.minP, p.data("pressure")[i]);
        const double x = p.data("position")[i];
        if (x <= lo || x >= hi) continue;
        const auto s = exact.at(x - x0, sim.time());
        e.rho += std::abs(p.data("density")[i] - s.rho);
        e.u += std::abs(p.data("velocity")[i] - s.u);
        e.p += std::abs(p.data("pressure")[i] - s.p);
        ++count;
    }
    e.rho /= count;
    e.u /= count;
    e.p /= count;
    return e;
}

} // namespace sph::test
