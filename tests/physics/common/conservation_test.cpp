// Conservation laws of the SPH equations (Liu & Liu 2003 sec. 4.3): summation density conserves mass exactly; the
// symmetric momentum forms conserve momentum to round-off; with the symmetric energy form total energy is conserved
// by the semi-discrete equations, so its drift is the integrator's error and must shrink at its order.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "../../support/acoustic_wave.hpp"
#include "../../support/shock_tube.hpp"
#include "io/snapshot_writer.hpp"

using namespace sph;

namespace {

double momentumScale(const Simulation<1>& sim) {
    const auto& p = sim.particles();
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        s += p.data("mass")[i] * std::abs(p.data("velocity")[i]);
    return s;
}

} // namespace

TEST(Conservation, MassIsExactAndMomentumToRoundOffInTheShockTube) {
    for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
        auto setup = test::liuTube(0.005, IntegratorType::LeapFrog, false); // free ends: no wall forces
        for (auto& pass : setup.passes) {
            if (auto* m = std::get_if<Momentum>(&pass)) m->form = form;
            if (auto* e = std::get_if<Energy>(&pass)) e->form = form;
        }
        Simulation<1> sim(std::move(setup));
        const Totals t0 = sim.totals();
        double worst = 0;
        for (int k = 0; k < 40; ++k) {
            sim.step();
            const Totals t = sim.totals();
            EXPECT_EQ(t.mass, t0.mass);
            worst = std::max(worst, std::abs(t.momentum[0] - t0.momentum[0]) / momentumScale(sim));
        }
        std::printf("relative momentum change (form %d): %.2e\n", static_cast<int>(form), worst);
        EXPECT_LT(worst, 1e-12);
    }
}

TEST(Conservation, EnergyDriftShrinksAtTheIntegratorsOrder) {
    // Velocity Verlet (second order) and RK4 (fourth): drift |E(T) - E(0)| / E(0) at dt and dt/2.
    auto drift = [](IntegratorType type, double dt) {
        Simulation<1> sim(test::acousticWave(dt, type, 100, 0.05));
        const double e0 = sim.totals().energy();
        const int steps = static_cast<int>(std::lround(0.32 / dt));
        for (int k = 0; k < steps; ++k)
            sim.step();
        return std::abs(sim.totals().energy() - e0) / e0;
    };
    const double v1 = drift(IntegratorType::VelocityVerlet, 0.008), v2 = drift(IntegratorType::VelocityVerlet, 0.004);
    const double r1 = drift(IntegratorType::RK4, 0.016), r2 = drift(IntegratorType::RK4, 0.008);
    std::printf("energy drift: Verlet %.3e -> %.3e (order %.2f), RK4 %.3e -> %.3e (order %.2f)\n", v1, v2,
                std::log2(v1 / v2), r1, r2, std::log2(r1 / r2));
    EXPECT_NEAR(std::log2(v1 / v2), 2.0, 0.4);
    EXPECT_NEAR(std::log2(r1 / r2), 4.0, 0.6);
    EXPECT_LT(v1, 1e-5); // and it is small in absolute terms
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalStates) {
    const int saved = omp_get_max_threads();
    auto runWith = [](int threads) {
        omp_set_num_threads(threads);
        auto setup = test::liuTube(0.005);
        setup.serialBelowPairs = 0; // every thread on every step, however small the scene
        Simulation<1> sim(std::move(setup));
        for (int k = 0; k < 40; ++k)
            sim.step();
        sim.synchronise();
        return sim.particles();
    };
    const auto a = runWith(1), b = runWith(2);
    omp_set_num_threads(saved);
    ASSERT_EQ(a.fieldNames(), b.fieldNames());
    for (const auto& name : a.fieldNames()) {
        const auto x = a.component(name), y = b.component(name);
        for (std::size_t i = 0; i < x.size(); ++i)
            ASSERT_EQ(x[i], y[i]) << name << " of particle " << i;
    }
    for (std::size_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(a.ids()[i], b.ids()[i]);
}

TEST(Determinism, OutputWrittenWithOneAndTwoThreadsIsIdentical) {
    // The HDF5 snapshots of a 3-D periodic gas (sorted-cell search, spatial re-sorting, every pair pass) written
    // with 1 and 2 threads hold bit-identical datasets.
    const int saved = omp_get_max_threads();
    const auto dir = std::filesystem::temp_directory_path() / ("sph_determinism_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto runWith = [&](int threads) {
        omp_set_num_threads(threads);
        SimulationSetup<3> s;
        const int m = 8;
        s.particles = Particles<3>(std::size_t(m * m * m));
        auto& p = s.particles;
        for (const char* f : {"mass", "smoothing_length", "density", "internal_energy"})
            p.addField(f, FieldKind::Scalar);
        p.addField("velocity", FieldKind::Vector);
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-0.2, 0.2);
        for (int i = 0; i < m * m * m; ++i) {
            const int idx[3] = {i % m, (i / m) % m, i / (m * m)};
            for (int d = 0; d < 3; ++d) {
                p.data("position", d)[i] = (idx[d] + 0.5 + u(rng)) / m;
                p.data("velocity", d)[i] = 0.1 * u(rng);
            }
            p.data("mass")[i] = 1.0 / (m * m * m);
            p.data("smoothing_length")[i] = 1.3 / m;
            p.data("density")[i] = 1;
            p.data("internal_energy")[i] = 1 + u(rng);
        }
        s.box = Box<3>::make({0, 0, 0}, {1, 1, 1}, {true, true, true});
        ArtificialViscosity av;
        s.passes = {SummationDensity{}, EquationOfState{}, Momentum{PressureForm::Symmetric, av, 0.0, {0, 0, 0}},
                    Energy{PressureForm::Symmetric, av, 0.0, ArtificialHeat{}}};
        s.integrator = IntegratorType::VelocityVerlet;
        s.timestep.dt = 2e-3;
        s.reorderEvery = 3;
        s.serialBelowPairs = 0; // every thread on every step, however small the scene
        Simulation<3> sim(std::move(s));
        const auto file = dir / ("run" + std::to_string(threads) + ".h5");
        SnapshotWriter<3, double> writer(file, RunInfo{"determinism", "cubic_spline", {}, {}});
        for (int k = 0; k < 12; ++k) {
            sim.step();
            if (k % 4 == 3) writer.write(sim.particles(), sim.time(), sim.stepCount());
        }
        return file;
    };
    const auto one = runWith(1), two = runWith(2);
    omp_set_num_threads(saved);
    ASSERT_EQ(snapshotCountInFile(one), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        double t1 = 0, t2 = 0;
        const auto a = readSnapshot<3, double>(one, k, &t1), b = readSnapshot<3, double>(two, k, &t2);
        EXPECT_EQ(t1, t2);
        ASSERT_EQ(a.fieldNames(), b.fieldNames());
        for (const auto& name : a.fieldNames())
            for (int c = 0; c < componentCount(a.kind(name), 3); ++c) {
                const auto x = a.component(name, c), y = b.component(name, c);
                ASSERT_TRUE(std::equal(x.begin(), x.end(), y.begin())) << name << " differs in snapshot " << k;
            }
        ASSERT_TRUE(std::equal(a.ids().begin(), a.ids().end(), b.ids().begin()));
    }
    std::filesystem::remove_all(dir);
}

TEST(Determinism, FusedMomentumAndEnergyEqualSeparatePasses) {
    // The engine runs an adjacent momentum + energy pair in one loop; the bits must not change.
    auto runWith = [](bool fuse) {
        auto setup = test::liuTube(0.005);
        setup.fusePasses = fuse;
        Simulation<1> sim(std::move(setup));
        for (int k = 0; k < 40; ++k)
            sim.step();
        return sim.particles();
    };
    const auto a = runWith(true), b = runWith(false);
    for (const auto& name : a.fieldNames()) {
        const auto x = a.component(name), y = b.component(name);
        ASSERT_TRUE(std::equal(x.begin(), x.end(), y.begin())) << name;
    }
}

TEST(Conservation, TheEnergyTotalHoldsThePotentialOfTheBodyForce) {
    // A particle in free fall (alone: no pressure force, only g) under velocity Verlet, which is exact for a constant
    // acceleration: kinetic + potential stays at its initial value to round-off while each changes by m g h.
    SimulationSetup<2> s;
    s.particles = Particles<2>(1);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.data("position", 1)[0] = 1.0;
    p.data("mass")[0] = 2.0;
    p.data("smoothing_length")[0] = 0.01;
    p.data("density")[0] = 1;
    s.passes = {EquationOfState{EosType::Isothermal, 1.0, 1.0, 1.0},
                Momentum{PressureForm::Symmetric, std::nullopt, 0.0, {0, -9.81, 0}}};
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.dt = 1e-3;
    Simulation<2> sim(std::move(s));
    const Totals t0 = sim.totals();
    EXPECT_NEAR(t0.potential, 2.0 * 9.81 * 1.0, 1e-12); // -m g . x
    for (int k = 0; k < 300; ++k)
        sim.step();
    const Totals t = sim.totals();
    const double fall = 0.5 * 9.81 * 0.3 * 0.3; // 0.44 m in 0.3 s
    EXPECT_NEAR(t.kinetic, 2.0 * 9.81 * fall, 1e-9);
    EXPECT_NEAR(t.energy(), t0.energy(), 1e-12 * t0.energy());
}
