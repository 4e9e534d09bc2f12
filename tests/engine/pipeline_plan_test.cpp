// The plan follows from what the passes declare they read and write (engine/pipeline_plan.hpp): passes listed inside
// a walk that commute with its parts run before or after it, so a scene is fused whatever order it lists commuting
// passes in, and gives the bits of the order it lists; passes that do not commute keep the walk apart.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/pipeline_plan.hpp"
#include "engine/simulation.hpp"
#include "physics/fused_walks.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

PipelinePlan planOf(const std::vector<Pass>& passes) {
    return PipelinePlan::make(passes, KernelType::QuinticSpline, HSymmetrisation::ArithmeticMean, true, true);
}

EquationOfState tait() {
    EquationOfState e;
    e.type = EosType::Tait;
    e.gamma = 7, e.rho0 = 1000, e.c0 = 20;
    return e;
}

} // namespace

TEST(PipelinePlan, CommuteFollowsTheDeclaredFields) {
    EXPECT_TRUE(commute(tait(), ContinuityDensity{}));         // pressure, sound speed vs density rate
    EXPECT_TRUE(commute(WallPressure{}, ContinuityDensity{})); // the mass form reads no density
    ContinuityDensity weighted;
    weighted.form = ContinuityForm::RhoWeighted;
    EXPECT_FALSE(commute(WallPressure{}, weighted));    // the walls' density enters the rho-weighted form
    EXPECT_FALSE(commute(tait(), Momentum{}));          // momentum reads the pressure
    EXPECT_FALSE(commute(Momentum{}, RepulsiveWall{})); // both add to the acceleration
}

TEST(PipelinePlan, PassesThatCommuteWithTheWalkDoNotKeepItApart) {
    // The order the hydrostatic tanks once listed: continuity first, the equation of state and wall pressure after.
    const std::vector<Pass> passes{ContinuityDensity{}, tait(), WallPressure{}, Momentum{}, DensityDiffusion{}};
    const PipelinePlan plan = planOf(passes);
    ASSERT_EQ(plan.steps.size(), 1u);
    const PlanStep& s = plan.steps[0];
    EXPECT_EQ(s.walk, walkIndex<ContinuityMomentumWalk>());
    EXPECT_EQ(s.before, (std::vector<std::size_t>{1, 2}));
    EXPECT_EQ(s.second, 3u);
    EXPECT_EQ(s.trailing, 4u);
    EXPECT_FALSE(plan.listFree); // the wall pressure reads neighbours: the list is kept

    // With the rho-weighted form the wall pressure must stay after continuity: no walk.
    ContinuityDensity weighted;
    weighted.form = ContinuityForm::RhoWeighted;
    const PipelinePlan apart = planOf({weighted, tait(), WallPressure{}, Momentum{}});
    EXPECT_EQ(apart.steps.size(), 4u);
    for (const PlanStep& step : apart.steps)
        EXPECT_FALSE(step.fused());

    // An equation of state between momentum and energy cannot move before the momentum that reads its pressure.
    const PipelinePlan gas = planOf({SummationDensity{}, Momentum{}, EquationOfState{}, Energy{}});
    for (const PlanStep& step : gas.steps)
        EXPECT_FALSE(step.fused());
}

// The shipped tank and the same scene with its passes listed continuity first: one plan, the same bits.
TEST(PipelinePlan, ListedOrderOfCommutingPassesGivesTheSameBits) {
    const auto file = sceneFile("hydrostatic_tank_2d");
    auto run = [&](const std::vector<std::string>& sets) {
        Simulation<2> sim(buildSetup<2>(loadScene(file, sets)));
        for (int k = 0; k < 20; ++k)
            sim.step();
        return std::make_pair(sim.describePlan(), sim.particles());
    };
    // Shipped: equation_of_state, wall_pressure, continuity_density, momentum, density_diffusion; reordered: the
    // continuity block first, each block with its own keys.
    const auto [shippedPlan, shipped] = run({});
    const Scene scene = loadScene(file);
    ASSERT_EQ(scene.table["passes"].as_array()->size(), 5u);
    toml::table t = scene.table;
    auto& passes = *t["passes"].as_array();
    const toml::table eos = *passes[0].as_table(), wall = *passes[1].as_table(), cont = *passes[2].as_table();
    passes.clear();
    for (const auto* p : {&cont, &eos, &wall})
        passes.push_back(*p);
    passes.push_back(*scene.table["passes"].as_array()->get(3)->as_table());
    passes.push_back(*scene.table["passes"].as_array()->get(4)->as_table());
    std::ostringstream text;
    text << t;
    Simulation<2> reordered(buildSetup<2>(parseScene(text.str(), "hydrostatic_tank_2d")));
    for (int k = 0; k < 20; ++k)
        reordered.step();
    ASSERT_EQ(shippedPlan.size(), 3u); // eos, wall pressure, the walk
    const auto plan = reordered.describePlan();
    ASSERT_EQ(plan.size(), 1u);
    EXPECT_NE(plan[0].find("equation_of_state, wall_pressure (before the walk), then walk: continuity_density + "
                           "momentum + density_diffusion"),
              std::string::npos)
        << plan[0];
    const auto& a = shipped;
    const auto& b = reordered.particles();
    ASSERT_EQ(a.size(), b.size());
    for (const auto& name : {field::position, field::velocity, field::density, field::pressure})
        for (int c = 0; c < (name == field::density || name == field::pressure ? 1 : 2); ++c)
            for (std::size_t i = 0; i < a.size(); ++i)
                ASSERT_EQ(a.data(name, c)[i], b.data(name, c)[i]) << name << "[" << c << "] of particle " << i;
}
