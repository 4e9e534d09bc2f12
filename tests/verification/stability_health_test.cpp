// The stability suite, item 4: a time step well above the CFL limit blows the run up, and the engine's health checks
// (SimulationSetup::health, engine/simulation.hpp) detect it, naming the particle, the quantity, the step and the
// likely cause; each check (energy jump, non-finite value, particle leaving the domain, collapsing step) is also
// exercised on its own. The `sph run` side (exit code, message, last good snapshot readable) is in
// tests/apps/sph_cli_test.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "scenes/scene.hpp"
#include "tests/support/shock_tube.hpp"

using namespace sph;

namespace {

/// The time-step policy's estimate (integrators/time_step.hpp: CFL and force limits, factors 0.3 and 0.25) of a 1-D
/// state, computed here from its fields.
double stableStep(const Simulation<1>& sim) {
    const auto& p = sim.particles();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + sim.setup().boundaryCount < p.size(); ++i) {
        const double h = p.data("smoothing_length")[i], c = p.data("sound_speed")[i];
        const double v = std::abs(p.data("velocity")[i]), a = std::abs(p.data("acceleration")[i]);
        best = std::min(best, 0.3 * h / (c + v));
        if (a > 0) best = std::min(best, 0.25 * std::sqrt(h / a));
    }
    return best;
}

/// Steps until a health check throws (at most maxSteps); returns the exception's message, "" if none threw.
template <int Dim>
std::string runUntilFailure(Simulation<Dim>& sim, int maxSteps, HealthCheckFailed::Cause* cause = nullptr) {
    try {
        for (int k = 0; k < maxSteps; ++k)
            sim.step();
    } catch (const HealthCheckFailed& e) {
        if (cause) *cause = e.cause();
        return e.what();
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

} // namespace

TEST(Stability, TimeStepWellAboveTheCflLimitBlowsUpAndIsDetected) {
    // The Liu tube with dt = 0.02, 6x the policy's estimate of the initial state (the force limit at the diaphragm,
    // 0.0033; the CFL limit is 0.0038): leap-frog is unstable beyond h/c, and the energy grows by 13% of its scale
    // in the second step.
    constexpr double dt = 0.02;
    Simulation<1> sim(test::liuTube(dt));
    const double ratio = dt / stableStep(sim);
    HealthCheckFailed::Cause cause{};
    const std::string message = runUntilFailure(sim, 10, &cause);
    std::printf("dt = %.3f = %.2f x the stable-step estimate: %s\n", dt, ratio, message.c_str());
    ASSERT_FALSE(message.empty()) << "the blow-up went undetected";
    EXPECT_EQ(cause, HealthCheckFailed::Cause::EnergyJump);
    EXPECT_LE(sim.stepCount(), 3); // caught in its first steps (measured: step 2)
    // The message names the step, the quantity, a particle and the cause with the ratio computed above.
    char expected[64];
    std::snprintf(expected, sizeof expected, "is %.2gx the stable-step estimate of the initial state", ratio);
    EXPECT_TRUE(contains(message, "step " + std::to_string(sim.stepCount()) + " (t = ")) << message;
    EXPECT_TRUE(contains(message, "the total energy")) << message;
    EXPECT_TRUE(contains(message, "particle id ")) << message;
    EXPECT_TRUE(contains(message, expected)) << message;
    EXPECT_TRUE(contains(message, "lower time_step.dt or use time_step.mode = \"adaptive\"")) << message;

    // Without the energy check the run goes on, its state finite but meaningless: no NaN appears in 50 steps, which
    // is why the energy check exists (measured: the total energy grows 5e11-fold by t = 1).
    auto unchecked = test::liuTube(dt);
    unchecked.health.energyJump = 0;
    Simulation<1> silent(std::move(unchecked));
    const double e0 = silent.totals().energy();
    EXPECT_EQ(runUntilFailure(silent, 50), "");
    std::printf("energy check off: E(t = 1) / E(0) = %.3g\n", silent.totals().energy() / e0);
    EXPECT_GT(silent.totals().energy() / e0, 100.0);

    // The remedies the message names: the adaptive policy (and any dt within the estimate) run the same tube to
    // t = 0.2 with every check passing.
    auto adaptive = test::liuTube(dt);
    adaptive.timestep.mode = TimeStepMode::Adaptive;
    Simulation<1> cured(std::move(adaptive));
    while (cured.time() < 0.2 - 1e-12)
        ASSERT_NO_THROW(cured.step(0.2 - cured.time())) << "at step " << cured.stepCount();
    std::printf("adaptive: t = 0.2 in %lld steps\n", static_cast<long long>(cured.stepCount()));
}

namespace {

/// The Liu tube without artificial viscosity: no force depends on velocity, so one particle's velocity can be changed
/// without touching any other particle's rates.
SimulationSetup<1> inviscidTube(double dt) {
    auto s = test::liuTube(dt);
    for (auto& pass : s.passes) {
        if (auto* m = std::get_if<Momentum>(&pass)) m->artificialViscosity.reset();
        if (auto* e = std::get_if<Energy>(&pass)) e->artificialViscosity.reset();
    }
    return s;
}

std::int64_t idAt(const Simulation<1>& sim, std::size_t i) {
    return sim.particles().ids()[i];
}

} // namespace

TEST(HealthChecks, ParticleLeavingTheDomainIsNamed) {
    // A slab of gas, [0.9, 0.98], moving at +1 in the closed box [0, 1]: no wall stops it, and the free edge's
    // pressure pushes the last particle (id 39) out first, at t ~ 0.013 (steps of 2e-4, CFL number 0.13).
    auto make = [](Box<1> box) {
        SimulationSetup<1> s;
        constexpr int n = 40;
        s.particles = Particles<1>(n);
        auto& p = s.particles;
        for (const char* f : {"mass", "smoothing_length", "density", "internal_energy"})
            p.addField(f, FieldKind::Scalar);
        p.addField("velocity", FieldKind::Vector);
        for (int i = 0; i < n; ++i) {
            p.data("position")[i] = 0.9 + (i + 0.5) * 0.002;
            p.data("velocity")[i] = 1;
            p.data("mass")[i] = 0.002;
            p.data("smoothing_length")[i] = 0.0026;
            p.data("density")[i] = 1;
            p.data("internal_energy")[i] = 1;
        }
        s.box = box;
        s.passes = test::liuTube(0.005).passes;
        s.integrator = IntegratorType::VelocityVerlet;
        s.timestep.dt = 2e-4;
        return s;
    };
    Simulation<1> sim(make(Box<1>::make({0.0}, {1.0}, {false})));
    HealthCheckFailed::Cause cause{};
    const std::string message = runUntilFailure(sim, 500, &cause);
    std::printf("%s\n", message.c_str());
    EXPECT_EQ(cause, HealthCheckFailed::Cause::Domain);
    EXPECT_TRUE(contains(message, "particle id 39 left the domain: position[0] = 1.0")) << message;
    EXPECT_TRUE(contains(message, "outside [0, 1]")) << message;
    EXPECT_TRUE(contains(message, "during step " + std::to_string(sim.stepCount() + 1))) << message;
    // With the axis open, the same 500 steps (t = 0.1) run through.
    Simulation<1> open(make(Box<1>::unbounded()));
    EXPECT_EQ(runUntilFailure(open, 500), "");
}

TEST(HealthChecks, NonFiniteValuesAreNamedWithTheirParticleAndField) {
    // A state changed by hand is checked before the next step: an infinite velocity is named as such, and the step
    // is not taken. (Without invalidate(): re-evaluated rates would carry the infinity to the neighbours first.)
    {
        Simulation<1> sim(inviscidTube(0.005));
        sim.step();
        const std::int64_t id = idAt(sim, 100);
        sim.particles().data("velocity")[100] = std::numeric_limits<double>::infinity();
        HealthCheckFailed::Cause cause{};
        const std::string message = runUntilFailure(sim, 3, &cause);
        EXPECT_EQ(cause, HealthCheckFailed::Cause::NonFinite);
        EXPECT_TRUE(contains(message, "step 1 (t = 0.005): particle id " + std::to_string(id) +
                                          " has a non-finite velocity (inf)"))
            << message;
        EXPECT_EQ(sim.stepCount(), 1);
    }
    // A value going bad inside a step (played here by writing through a reference held across the step, which the
    // engine cannot see): found after the step, in the first particle the NaN pressure reached.
    {
        Simulation<1> sim(inviscidTube(0.005));
        auto& store = sim.particles();
        sim.step();
        store.data("internal_energy")[100] = std::nan("");
        HealthCheckFailed::Cause cause{};
        const std::string message = runUntilFailure(sim, 3, &cause);
        std::printf("%s\n", message.c_str());
        EXPECT_EQ(cause, HealthCheckFailed::Cause::NonFinite);
        EXPECT_TRUE(contains(message, "step 2 (t = 0.01): particle id ")) << message;
        EXPECT_TRUE(contains(message, " has a non-finite ")) << message;
        EXPECT_EQ(sim.stepCount(), 2);
    }
    // The initial state is checked too: an infinite body force.
    {
        auto setup = inviscidTube(0.005);
        std::get<Momentum>(setup.passes[2]).bodyForce = {std::numeric_limits<double>::infinity(), 0, 0};
        try {
            Simulation<1> sim(std::move(setup));
            ADD_FAILURE() << "an infinite acceleration was accepted";
        } catch (const HealthCheckFailed& e) {
            EXPECT_TRUE(contains(e.what(), "step 0 (t = 0): particle id 0 has a non-finite acceleration (inf)"))
                << e.what();
            EXPECT_TRUE(contains(e.what(), "the initial state is inconsistent")) << e.what();
        }
    }
}

TEST(HealthChecks, CollapsingTimeStepIsReportedWithTheStateStillGood) {
    // Adaptive steps; then one particle is given |v| = 1e9, so the CFL limit asks for 0.3 h / 1e9 = 4.5e-12, 1e-9 of
    // the first step (below the default bound 1e-6). The check fires before the step: time, step count and
    // positions are those of the good state.
    auto setup = inviscidTube(0.005);
    setup.timestep.mode = TimeStepMode::Adaptive;
    Simulation<1> sim(std::move(setup));
    for (int k = 0; k < 3; ++k)
        sim.step();
    const std::int64_t id = idAt(sim, 100);
    sim.particles().data("velocity")[100] = 1e9;
    sim.invalidate();
    const double t = sim.time(), x = sim.particles().data("position")[100];
    HealthCheckFailed::Cause cause{};
    const std::string message = runUntilFailure(sim, 1, &cause);
    std::printf("%s\n", message.c_str());
    EXPECT_EQ(cause, HealthCheckFailed::Cause::DtCollapse);
    EXPECT_TRUE(contains(message, "the time step collapsed to 4.5e-12")) << message;
    EXPECT_TRUE(contains(message, "the CFL limit of particle id " + std::to_string(id))) << message;
    EXPECT_TRUE(contains(message, "The state is that before this step")) << message;
    EXPECT_EQ(sim.stepCount(), 3);
    EXPECT_EQ(sim.time(), t);
    EXPECT_EQ(sim.particles().data("position")[100], x);
}

TEST(HealthChecks, SettingsComeFromTheSceneAndAreValidated) {
    const char* scene = R"(
[scene]
dimension = 1
end_time = 0.1
[time_step]
dt = 0.01
[health]
energy_jump = 0.5
dt_collapse = 1e-3
[[particles]]
lo = [0.0]
hi = [1.0]
spacing = 0.1
density = 2.0
internal_energy = 1.0
smoothing_length_factor = 1.5
[[passes]]
type = "summation_density"
[[passes]]
type = "equation_of_state"
gamma = 1.4
)";
    const auto setup = buildSetup<1>(parseScene(scene, "health"));
    EXPECT_EQ(setup.health.energyJump, 0.5);
    EXPECT_EQ(setup.health.dtCollapse, 1e-3);
    const HealthChecks defaults;
    const auto plain = buildSetup<1>(parseScene(scene, "health", std::vector<std::string>{"health={}"}));
    EXPECT_EQ(plain.health.energyJump, defaults.energyJump);
    EXPECT_EQ(plain.health.dtCollapse, defaults.dtCollapse);
    try {
        parseScene(scene, "health", std::vector<std::string>{"health.dt_collapse=1"});
        ADD_FAILURE() << "dt_collapse = 1 accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_TRUE(contains(e.what(), "health.dt_collapse")) << e.what();
    }
    auto bad = test::liuTube(0.005);
    bad.health.energyJump = -1;
    EXPECT_THROW(Simulation<1>(std::move(bad)), InvalidArgument);
}
