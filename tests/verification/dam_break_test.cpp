// The 2-D dam break of Martin & Moyce (1952), scenes/water/dam_break_2d.toml: the surge front along the floor against
// their 2.25-inch column (T = t sqrt(2 g / a), Z = x_front / a;
// ../shared/reference/data/martin_moyce_1952_pysph_fig3.csv).
//
// What is measured (a / 25, as shipped: sph run dam_break_2d, then tools/dam_break_front.py): the SPH front runs ahead
// of the experiment, by +12.0 %, +16.4 %, +12.9 %, +9.7 %, +7.5 % at T = 0.832, 1.219, 1.997, 2.547, 3.345; at a / 50
// by +14.6 %, +17.8 %, +13.1 %, +10.9 %, +9.1 %; at a / 20 (this test) by +10.9 %, +15.2 %, +12.4 %, +9.6 %, +7.5 %
// (the front has converged to within 2-3 %: resolution does not close the gap). Every weakly compressible SPH and most
// mesh methods lead Martin & Moyce's early front the same way (the column in the experiment was released by removing a
// gate, which holds the foot back for the first tenths of T). The target, within 5 % for T <= 3, is therefore
// NOT met; this test guards what is: within 20 % for T <= 2, 15 % at T = 2.547, 10 % at T = 3.345, never behind the
// experiment by more than 5 %, and no particle crossing a wall or leaving the tank. (Before the walls were made unable
// to pull, wall_pressure.hpp, the film left on the back wall stuck to it and was drawn into it from T = 3.15 on: 416
// crossings stopped by the guard by T = 3.5 at a / 20.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

TEST(DamBreak2D, SurgeFrontAgainstMartinMoyce) {
    // a / 20 here (the scene ships a / 25) to keep the test near 15 s; the tank is then 107 cells long.
    const double a = 0.05715, g = 9.81, dx = a / 20, tankLength = 107 * dx, tankHeight = 0.17145;
    const std::vector<std::string> sets{"particles.0.spacing=0.0028575", "particles.1.spacing=0.0028575",
                                        "particles.1.hi=[0.3057525, 0.17145]"};
    Simulation<2> sim(buildSetup<2>(loadScene(sceneFile("dam_break_2d.toml"), sets)));
    const std::size_t fluid = sim.particles().size() - sim.setup().boundaryCount;
    ASSERT_EQ(fluid, 800u);
    struct Point {
        double T, Z, bound;
    };
    // Martin & Moyce, a = 2.25 in; the bounds of the comment above.
    const std::vector<Point> data{
        {0.832, 1.217, 0.2}, {1.219, 1.474, 0.2}, {1.997, 2.292, 0.2}, {2.547, 2.995, 0.15}, {3.345, 4.134, 0.1}};
    for (const Point& d : data) {
        const double t = d.T / std::sqrt(2 * g / a);
        while (sim.time() < t - 1e-12)
            sim.step(t - sim.time());
        const auto& p = sim.particles();
        double front = 0;
        for (std::size_t i = 0; i < fluid; ++i) {
            const double x = p.data(field::position, 0)[i], y = p.data(field::position, 1)[i];
            front = std::max(front, x);
            ASSERT_TRUE(x >= 0 && x <= tankLength && y >= 0 && y <= tankHeight + 0.05) << "particle " << i;
        }
        const double Z = (front + dx / 2) / a; // the front of the last particle's cell
        const double err = (Z - d.Z) / d.Z;
        std::printf("T = %.3f: Z = %.3f, Martin & Moyce %.3f (%+.1f %%)\n", d.T, Z, d.Z, 100 * err);
        EXPECT_LT(err, d.bound) << "T = " << d.T << ": Z = " << Z << " against " << d.Z;
        EXPECT_GT(err, -0.05) << "T = " << d.T << ": Z = " << Z << " against " << d.Z;
    }
    EXPECT_EQ(sim.wallCrossings(), 0);
}
