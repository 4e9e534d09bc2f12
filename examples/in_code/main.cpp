// Consumer example 2: a simulation built in code, without a scene file: a standing sound wave in a periodic square of
// ideal gas (32 x 32 particles), stepped with a per-step callback. Everything a scene file can say is a field of
// sph::SimulationSetup: particles, domain, kernel, search, passes, integrator, time-step policy, health checks.
//   in_code [OUT.h5]
// Exit code 0 when momentum and energy are conserved (bounds below), 1 otherwise.
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>

#include "engine/run.hpp"
#include "io/snapshot_writer.hpp"

int main(int argc, char** argv) {
    constexpr int n = 32;
    constexpr double dx = 1.0 / n, rho = 1, e0 = 1, amplitude = 1e-2;
    sph::SimulationSetup<2> setup;
    setup.scene = "sound_wave_in_code";
    setup.particles = sph::Particles<2>(n * n);
    auto& p = setup.particles;
    for (const char* f : {"mass", "smoothing_length", "internal_energy"})
        p.addField(f, sph::FieldKind::Scalar);
    p.addField("velocity", sph::FieldKind::Vector);
    for (int i = 0; i < n * n; ++i) {
        const double x = (i % n + 0.5) * dx, y = (i / n + 0.5) * dx;
        p.data("position", 0)[i] = x;
        p.data("position", 1)[i] = y;
        p.data("velocity", 0)[i] = amplitude * std::sin(2 * std::numbers::pi * x); // a standing wave along x
        p.data("mass")[i] = rho * dx * dx;
        p.data("smoothing_length")[i] = 1.3 * dx;
        p.data("internal_energy")[i] = e0;
    }
    setup.box = sph::Box<2>::make({0, 0}, {1, 1}, {true, true});
    setup.kernel = sph::KernelType::WendlandC2;
    setup.search = sph::SearchType::SortedCells;
    sph::Momentum momentum;
    momentum.artificialViscosity = sph::ArtificialViscosity{};
    sph::Energy energy;
    energy.artificialViscosity = momentum.artificialViscosity;
    setup.passes = {sph::SummationDensity{}, sph::EquationOfState{}, momentum, energy};
    setup.integrator = sph::IntegratorType::VelocityVerlet;
    setup.timestep.mode = sph::TimeStepMode::Adaptive;

    try {
        sph::Simulation<2> sim(std::move(setup));
        const sph::Totals start = sim.totals();
        double worstMomentum = 0;
        // The callback sees the state after every step; returning false would stop the run.
        const auto steps = sph::runUntil(sim, 0.5, [&](const sph::Simulation<2>& s) {
            const sph::Totals t = s.totals();
            worstMomentum = std::max(worstMomentum, std::hypot(t.momentum[0], t.momentum[1]));
            if (s.stepCount() % 10 == 0)
                std::printf("step %3lld  t = %.4f  kinetic %.6e  total energy %.12f\n",
                            static_cast<long long>(s.stepCount()), s.time(), t.kinetic, t.energy());
            return true;
        });
        if (argc > 1) {
            sim.synchronise();
            sph::SnapshotWriter<2, double> writer(argv[1], sph::RunInfo{"sound_wave_in_code", "wendland_c2", {}, {}});
            writer.write(sim.particles(), sim.time(), sim.stepCount());
        }
        const sph::Totals end = sim.totals();
        const double drift = std::abs(end.energy() - start.energy()) / start.energy();
        std::printf("%lld steps to t = %.3f: |momentum| <= %.2e, relative energy change %.2e\n",
                    static_cast<long long>(steps), sim.time(), worstMomentum, drift);
        // Symmetric pressure and viscosity forms: momentum (zero at the start by symmetry of the sine) stays zero to
        // round-off, ~1e-16 x sum m|v| = 1e-18. The total energy changes only by the integrator's error, O(dt^2) with
        // velocity Verlet; 1e-6 is 50x the 2.0e-8 this run shows.
        return worstMomentum < 1e-14 && drift < 1e-6 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "in_code: %s\n", e.what());
        return 1;
    }
}
