// The time-step policy (Monaghan 1992; Liu & Liu 2003 sec. 4.6): the most restrictive of the CFL, force and
// viscous limits, clamped to [dt_min, dt_max]; recomputed here from the particle fields by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/shock_tube.hpp"

using namespace sph;

namespace {

// A moving, viscous gas: the Liu tube with a velocity field and a Newtonian viscosity (strain-rate pass added).
SimulationSetup<1> viscousTube(double mu) {
    auto s = test::liuTube(0.005);
    auto& p = s.particles;
    p.addField("velocity", FieldKind::Vector);
    for (std::size_t i = 0; i < p.size(); ++i)
        p.data("velocity")[i] = 0.3 * std::sin(7.0 * p.data("position")[i]);
    for (auto& pass : s.passes) {
        if (auto* m = std::get_if<Momentum>(&pass)) m->viscosity = mu;
        if (auto* e = std::get_if<Energy>(&pass)) e->viscosity = mu;
    }
    s.passes.insert(s.passes.begin() + 2, StrainRate{});
    s.timestep.mode = TimeStepMode::Adaptive;
    return s;
}

double expectedDt(const Simulation<1>& sim, double mu) {
    const auto& ts = sim.setup().timestep;
    const auto& p = sim.particles();
    double best = INFINITY;
    for (std::size_t i = 0; i + sim.setup().boundaryCount < p.size(); ++i) { // moving particles only
        const double h = p.data("smoothing_length")[i], c = p.data("sound_speed")[i];
        const double v = std::abs(p.data("velocity")[i]), a = std::abs(p.data("acceleration")[i]);
        best = std::min(best, ts.cfl * h / (c + v));
        if (a > 0) best = std::min(best, ts.force * std::sqrt(h / a));
        if (mu > 0) best = std::min(best, ts.viscous * p.data("density")[i] * h * h / mu);
    }
    return std::clamp(best, ts.dtMin, ts.dtMax);
}

} // namespace

TEST(TimeStep, AdaptiveIsTheMostRestrictiveLimit) {
    for (double mu : {0.0, 1e-4, 1e-2}) { // no viscous limit; a mild one; one that dominates
        Simulation<1> sim(viscousTube(mu));
        EXPECT_DOUBLE_EQ(sim.proposedDt(), expectedDt(sim, mu)) << "mu = " << mu;
        for (int k = 0; k < 5; ++k)
            sim.step();
        EXPECT_DOUBLE_EQ(sim.proposedDt(), expectedDt(sim, mu)) << "mu = " << mu << " after 5 steps";
    }
    // The viscous limit dominates for the large viscosity: rho h^2 / mu = 0.25 * 0.015^2 / 0.01 * 0.125 = 7e-4.
    Simulation<1> viscous(viscousTube(1e-2));
    EXPECT_NEAR(viscous.proposedDt(), 0.125 * 0.25 * 0.015 * 0.015 / 1e-2, 2e-4);
}

TEST(TimeStep, ClampsAndFixedSteps) {
    auto s = viscousTube(0);
    s.timestep.dtMax = 1e-4;
    Simulation<1> capped(std::move(s));
    EXPECT_EQ(capped.proposedDt(), 1e-4);
    EXPECT_EQ(capped.step(), 1e-4);
    EXPECT_EQ(capped.step(3e-5), 3e-5) << "a caller's maxDt (an output time) wins";
    Simulation<1> fixed(test::liuTube(0.005));
    EXPECT_EQ(fixed.proposedDt(), 0.005);
}

TEST(TimeStep, BadValuesNameTheKey) {
    TimeStepPolicy p;
    p.cfl = -1;
    try {
        p.validate();
        FAIL();
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("time_step.cfl"), std::string::npos) << e.what();
    }
    p = {};
    p.dtMax = 0;
    EXPECT_THROW(p.validate(), InvalidArgument);
}
