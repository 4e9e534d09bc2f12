// The dam break of Lobovsky et al. (2014, J. Fluids Struct. 48, 407-434), H = 300 mm,
// scenes/water/dam_break_lobovsky.toml as shipped (H/30): when the water reaches the pressure sensors on the opposite
// wall, against the experiment (docs/lobovsky_2014_sensors.csv, from the public copy of their Fig. 18 in
// TNL-Project/TNL-SPH).
//
// The sensor pressure is tools/dam_break_pressure.py's: the Shepard interpolation over the fluid particles, with the
// scene's quintic spline and h = dx, at the sensor point on the wall face; the arrival is the first time it exceeds
// 0.1 rho g H (the experiment's noise is below 0.01 rho g H). The experiment's arrival: t sqrt(g/H) = 2.4438 at
// sensor 1 (3 mm), 2.5161 at sensor 3 (30 mm). Measured (sph run + the tool, snapshots every 1 ms): H/30 arrives at
// 2.522 at both (+3.2 %, +0.2 %), H/60 at 2.488 and 2.522 (+1.8 %, +0.2 %): later than the experiment, and less so
// with resolution. The bounds: not more than 5 % late (the H/30 figure plus the 1.8 points by which resolution
// moved it) and not more than 2 % early (no run has arrived early; an early arrival would mean dissipation lost).
// Before t sqrt(g/H) = 2.3 the sensors must be dry (no fluid particle within the kernel support of the sensor point):
// the water reaches them after 2.44 in the experiment and in every run. About 16 s on 2 threads (to t = 0.47 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "engine/simulation.hpp"
#include "kernels/quintic_spline.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

TEST(DamBreakLobovsky, ArrivalAtTheOppositeWallSensors) {
    const double H = 0.3, g = 9.81, rho0 = 1000, dx = 0.01, h = dx, wall = 1.61;
    const double tScale = std::sqrt(g / H);               // t* = t sqrt(g/H)
    const std::vector<double> sensorY{0.003, 0.03};       // Lobovsky's sensors 1 and 3
    const std::vector<double> experiment{2.4438, 2.5161}; // their arrival in t* (docs/lobovsky_2014_sensors.csv)
    Simulation<2> sim(buildSetup<2>(loadScene(sceneFile("dam_break_lobovsky.toml"))));
    const std::size_t fluid = sim.particles().size() - sim.setup().boundaryCount;
    ASSERT_EQ(fluid, 1800u); // the shipped H/30

    // Shepard pressure at a sensor and whether any fluid particle is within the support (the particle volumes are
    // all dx^2 to within the weakly compressible density change, < 1 %, which the ratio does not feel).
    auto sensor = [&](double y, bool& wet) {
        const auto& p = sim.particles();
        const auto* px = p.data(field::position, 0);
        const auto* py = p.data(field::position, 1);
        const auto* pp = p.data(field::pressure);
        double sw = 0, swp = 0;
        for (std::size_t i = 0; i < fluid; ++i) {
            const double r = std::hypot(px[i] - wall, py[i] - y);
            if (r >= QuinticSpline<2>::kappa * h) continue;
            const double w = QuinticSpline<2>::W(r, h); // the scene's kernel
            sw += w, swp += w * pp[i];
        }
        wet = sw > 0;
        return sw > 0 ? swp / sw : 0.0;
    };

    std::vector<double> arrival(sensorY.size(), -1);
    const double sample = 0.0005, tEnd = 0.47; // t* = 2.69: past both arrivals at every resolution measured
    for (double t = sample; t <= tEnd + 1e-12; t += sample) {
        while (sim.time() < t - 1e-12)
            sim.step(t - sim.time());
        for (std::size_t k = 0; k < sensorY.size(); ++k) {
            bool wet = false;
            const double pStar = sensor(sensorY[k], wet) / (rho0 * g * H);
            if (sim.time() * tScale < 2.3) {
                ASSERT_FALSE(wet) << "sensor at y = " << sensorY[k] << " wet at t = " << t;
            }
            if (arrival[k] < 0 && pStar > 0.1) arrival[k] = sim.time() * tScale;
        }
    }
    for (std::size_t k = 0; k < sensorY.size(); ++k) {
        ASSERT_GT(arrival[k], 0) << "the water never reached the sensor at y = " << sensorY[k];
        const double err = (arrival[k] - experiment[k]) / experiment[k];
        std::printf("sensor at %.0f mm: arrival t* = %.4f, Lobovsky et al. %.4f (%+.1f %%)\n", 1000 * sensorY[k],
                    arrival[k], experiment[k], 100 * err);
        EXPECT_LT(err, 0.05) << "sensor at y = " << sensorY[k];
        EXPECT_GT(err, -0.02) << "sensor at y = " << sensorY[k];
    }
}
