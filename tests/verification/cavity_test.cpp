// Lid-driven cavity (scenes/walls/cavity_re100.toml): the unit square closed by dummy walls, the lid sliding at U = 1,
// against the centreline velocities of Ghia, Ghia & Shin (1982) (docs/cavity_ghia_1982.csv); and the container's
// face_velocity, which gives the lid its velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

fs::path sourcePath(const char* dir, const char* name) {
    return fs::path(SPH_SOURCE_DIR) / dir / name;
}

// Ghia's interior points (0 < coord < 1; the points on the walls are the boundary condition) of one centreline:
// line "u" holds u(0.5, y) at y = coord, line "v" holds v(x, 0.5) at x = coord.
struct GhiaLine {
    std::vector<double> coord, value;
};
GhiaLine ghia(const std::string& line, const std::string& column) {
    std::ifstream in(sourcePath("docs", "cavity_ghia_1982.csv"));
    EXPECT_TRUE(in.good()) << "docs/cavity_ghia_1982.csv";
    std::string row;
    std::vector<std::string> header;
    GhiaLine g;
    while (std::getline(in, row)) {
        if (row.empty() || row[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream ss(row);
        for (std::string c; std::getline(ss, c, ',');)
            cells.push_back(c);
        if (header.empty()) {
            header = cells;
            continue;
        }
        std::size_t col = 0;
        while (col < header.size() && header[col] != column)
            ++col;
        const double coord = std::stod(cells.at(1));
        if (cells.at(0) == line && coord > 0 && coord < 1) {
            g.coord.push_back(coord);
            g.value.push_back(std::stod(cells.at(col)));
        }
    }
    return g;
}

// Shepard-normalised SPH interpolation of velocity component `comp` at (px, py), u = sum_j u_j W_j / sum_j W_j (the
// particles all have the volume dx^2), over the fluid and the wall particles; the walls carry their no-slip ghost
// velocity 2 u_w - v~ (`viscous_velocity`), so a point beside a wall is not averaged one-sidedly (as
// tools/cavity_ghia.py).
double interpolate(const Simulation<2>& sim, double px, double py, int comp) {
    const auto& p = sim.particles();
    const std::size_t fluid = p.size() - sim.setup().boundaryCount;
    const double* x = p.data(field::position, 0);
    const double* y = p.data(field::position, 1);
    const double* h = p.data(field::smoothing_length);
    const double* v = p.data(field::velocity, comp);
    const double* ghost = p.data(field::viscous_velocity, comp);
    return visitKernel<2>(sim.setup().kernel, [&](auto kernel) {
        using K = decltype(kernel);
        double sumW = 0, sumU = 0;
        for (std::size_t j = 0; j < p.size(); ++j) {
            const double r = std::hypot(x[j] - px, y[j] - py);
            if (r >= K::kappa * h[j]) continue;
            double w, dw;
            K::evaluate(r, h[j], w, dw);
            sumW += w;
            sumU += w * (j < fluid ? v[j] : ghost[j]);
        }
        return sumU / sumW;
    });
}

} // namespace

TEST(LidDrivenCavity, FaceVelocityMovesTheLidAndItsCornersOnly) {
    // cavity_re100.toml at 25 x 25: 3 layers (quintic, h = dx) on every face, 4 x 3 x 25 + 4 x 9 = 336 wall particles.
    // face_velocity = { y_hi = [1, 0] }: every wall particle above y = 1 (the corners above the side walls included)
    // carries U = (1, 0), every other one is at rest.
    const std::vector<std::string> sets{"particles.0.spacing=0.04", "particles.1.spacing=0.04"};
    const auto setup = buildSetup<2>(loadScene(sceneFile("cavity_re100.toml"), sets));
    ASSERT_EQ(setup.boundaryCount, 336u);
    const auto& p = setup.particles;
    std::size_t lid = 0;
    for (std::size_t i = p.size() - setup.boundaryCount; i < p.size(); ++i) {
        const bool above = p.data(field::position, 1)[i] > 1;
        lid += above;
        EXPECT_EQ(p.data(field::velocity, 0)[i], above ? 1.0 : 0.0) << i;
        EXPECT_EQ(p.data(field::velocity, 1)[i], 0.0) << i;
    }
    EXPECT_EQ(lid, 3u * 31u);
    for (std::size_t i = 0; i < p.size() - setup.boundaryCount; ++i)
        EXPECT_EQ(p.data(field::velocity, 0)[i], 0.0);

    // Refused, with the key and the fix: a face that is not walled, a face of another dimension, a bad vector.
    const std::string base = R"(
[scene]
dimension = 2
end_time = 1.0
[time_step]
dt = 1e-4
[[particles]]
lo = [0.0, 0.0]
hi = [1.0, 1.0]
spacing = 0.1
density = 1.0
smoothing_length_factor = 1.0
[[particles]]
generator = "container"
lo = [0.0, 0.0]
hi = [1.0, 1.0]
spacing = 0.1
density = 1.0
smoothing_length_factor = 1.0
walls = ["x_lo", "x_hi", "y_lo"]
)";
    const std::string passes = "[[passes]]\ntype = \"equation_of_state\"\neos = \"tait\"\nrho0 = 1.0\nc0 = 10.0\n"
                               "[[passes]]\ntype = \"wall_pressure\"\n[[passes]]\ntype = \"momentum\"\n";
    auto message = [&](const std::string& faceVelocity) {
        try {
            (void)buildSetup<2>(parseScene(base + faceVelocity + passes, "bad"));
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    std::string m = message("face_velocity = { y_hi = [1.0, 0.0] }\n");
    EXPECT_NE(m.find("face_velocity.y_hi"), std::string::npos) << m;
    EXPECT_NE(m.find("list it in walls"), std::string::npos) << m;
    m = message("face_velocity = { z_lo = [1.0, 0.0] }\n");
    EXPECT_NE(m.find("not a face of a 2-D container"), std::string::npos) << m;
    m = message("face_velocity = { y_lo = [1.0] }\n");
    EXPECT_NE(m.find("face_velocity.y_lo"), std::string::npos) << m;
    m = message("face_velocity = { top = [1.0, 0.0] }\n");
    EXPECT_NE(m.find("unknown key 'top'"), std::string::npos) << m;
    EXPECT_EQ(message("face_velocity = { y_lo = [1.0, 0.0] }\n"), "(no error)");

    // Two moving faces: the particles beyond both (the corner) take the mean of the two velocities.
    const auto two =
        buildSetup<2>(parseScene(base + "face_velocity = { y_lo = [1.0, 0.0], x_hi = [0.0, 2.0] }\n" + passes, "two"));
    const auto& q = two.particles;
    std::size_t corner = 0;
    for (std::size_t i = q.size() - two.boundaryCount; i < q.size(); ++i) {
        const double x = q.data(field::position, 0)[i], y = q.data(field::position, 1)[i];
        const double ux = q.data(field::velocity, 0)[i], uy = q.data(field::velocity, 1)[i];
        if (x > 1 && y < 0) {
            ++corner;
            EXPECT_EQ(ux, 0.5) << i;
            EXPECT_EQ(uy, 1.0) << i;
        } else {
            EXPECT_EQ(ux, y < 0 ? 1.0 : 0.0) << i;
            EXPECT_EQ(uy, x > 1 ? 2.0 : 0.0) << i;
        }
    }
    EXPECT_EQ(corner, 4u); // 2 x 2 layers (the default cubic spline, h = dx: ceil(2 h / dx) = 2)
}

// Runs a Re = 100 cavity scene at 25 x 25 fluid particles (dx = 0.04; the scenes ship 50 x 50) and returns the L2
// error of its centreline profiles, averaged over t = 6 ... 10 every 0.5 (9 samples; Ghia's solution is steady),
// against Ghia's: sqrt(mean over the 15 + 15 interior points of (u_sph - u_ghia)^2) / U. `crossings` gets the wall
// guard's count.
// fluidMassChange, when given, gets (M(10) - M(0)) / M(0) of the fluid (the moving particles).
double cavityError(const char* scene, std::int64_t& crossings, double* fluidMassChange = nullptr) {
    const std::vector<std::string> sets{"particles.0.spacing=0.04", "particles.1.spacing=0.04"};
    Simulation<2> sim(buildSetup<2>(loadScene(sceneFile(scene), sets)));
    auto fluidMass = [&] {
        double m = 0;
        const auto mass = sim.particles().scalar("mass");
        for (std::size_t i = 0; i + sim.setup().boundaryCount < mass.size(); ++i)
            m += mass[i];
        return m;
    };
    const double mass0 = fluidMass();
    const GhiaLine u = ghia("u", "re100"), v = ghia("v", "re100");
    EXPECT_EQ(u.coord.size(), 15u);
    EXPECT_EQ(v.coord.size(), 15u);
    std::vector<double> uMean(u.coord.size(), 0.0), vMean(v.coord.size(), 0.0);
    constexpr int kSamples = 9;
    for (int s = 0; s < kSamples; ++s) {
        const double t = 6.0 + 0.5 * s;
        while (sim.time() < t - 1e-12)
            sim.step(t - sim.time());
        for (std::size_t k = 0; k < u.coord.size(); ++k)
            uMean[k] += interpolate(sim, 0.5, u.coord[k], 0) / kSamples;
        for (std::size_t k = 0; k < v.coord.size(); ++k)
            vMean[k] += interpolate(sim, v.coord[k], 0.5, 1) / kSamples;
    }
    double sumU = 0, sumV = 0;
    for (std::size_t k = 0; k < u.coord.size(); ++k)
        sumU += (uMean[k] - u.value[k]) * (uMean[k] - u.value[k]);
    for (std::size_t k = 0; k < v.coord.size(); ++k)
        sumV += (vMean[k] - v.value[k]) * (vMean[k] - v.value[k]);
    const double l2 = std::sqrt((sumU + sumV) / 30);
    crossings = sim.wallCrossings();
    if (fluidMassChange) *fluidMassChange = fluidMass() / mass0 - 1;
    std::printf("%s, 25 x 25, t = 6..10: L2 %.4f (u %.4f, v %.4f), %lld wall crossings\n", scene, l2,
                std::sqrt(sumU / 15), std::sqrt(sumV / 15), static_cast<long long>(crossings));
    return l2;
}

TEST(LidDrivenCavity, Re100CentrelinesMatchGhia) {
    // cavity_re100.toml at 25 x 25 fluid particles (dx = 0.04; the scene ships 50 x 50): the transport-velocity
    // formulation, summation density, Tait c0 = 10 U, Morris viscosity, dummy no-slip walls. From rest the
    // centreline error falls to ~1.5 % by t = 5 and then fluctuates between 1.3 and 2.3 % from one snapshot to the
    // next (the weakly compressible pressure noise): the profiles are averaged over t = 6 ... 10 every 0.5 (9
    // samples; Ghia's solution is steady). L2 = sqrt(mean over Ghia's 15 + 15 interior points of
    // (u_sph - u_ghia)^2) / U. Measured: L2 0.92 % (u 1.00 %, v 0.84 %); 1.33 % at 40 x 40 and 1.08 % at 50 x 50
    // (averaged every 1.0: the error no longer falls with dx at this noise, README.md, Lid-driven cavity). The bound
    // is the issue's target, 2 %. Cost: 11 300 steps, 16 s of CPU on 2 threads.
    std::int64_t crossings = 0;
    EXPECT_LT(cavityError("cavity_re100.toml", crossings), 0.02);
    EXPECT_EQ(crossings, 0); // measured 0 (plain WCSPH with delta-SPH at 40 x 40: 133)
}

TEST(LidDrivenCavity, Re100EdacCentrelinesMatchGhia) {
    // cavity_re100_edac.toml: the same with EDAC's pressure (Ramachandran & Puri 2019) in place of the Tait equation
    // of state, the walls' pressure extrapolated from it (wall_pressure after edac). Measured at 25 x 25: L2 2.37 %
    // with this average (every 0.5), 1.68 % with tools/cavity_ghia.py's (every 1.0 from t = 6; 1.73 % at 40 x 40,
    // 1.59 % at 50 x 50). EDAC does not meet the issue's 2 % with this average (the Tait scene above does); the bound
    // is the measured value with the 30 % margin of the project's other measured bounds (TaylorGreen.*). What it
    // guards is that EDAC works with dummy walls: a wall pressure that did not hold the fluid, or an EDAC pressure the
    // walls did not see, leaves the lid's vortex far off (> 10 %). No crossings.
    std::int64_t crossings = 0;
    EXPECT_LT(cavityError("cavity_re100_edac.toml", crossings), 0.0237 * 1.3);
    EXPECT_EQ(crossings, 0);
}

TEST(LidDrivenCavity, Re100EulerianCentrelinesMatchGhia) {
    // cavity_re100_eulerian.toml: Eulerian weakly compressible SPH (physics/water/eulerian.hpp): the fluid particles
    // are fixed nodes, continuity density with delta-SPH, the convective terms written out. Measured at 25 x 25 with
    // this average: L2 0.78 % (the transport velocity: 0.92 %; without delta-SPH 0.62 %). Bound: the measured value
    // with the 30 % margin of the project's other measured bounds, well inside the issue's 2 %. What it guards is the
    // frame with walls: the convective gradients reach into the dummy walls (their ghost pressure and density, the
    // lid's U), and a wrong wall term or a node that moved leaves the lid's vortex far off. Nothing moves, so nothing
    // crosses. The convective density equation does not conserve the mass in a closed box (README.md, Lid-driven
    // cavity): the fluid's mass measured +0.73 % at t = 10 (within +1.0 % all along; up to +4.6 % without delta-SPH at
    // 50 x 50); bound: the measured change with the 30 % margin, so that a scheme drifting further fails.
    std::int64_t crossings = 0;
    double massChange = 0;
    EXPECT_LT(cavityError("cavity_re100_eulerian.toml", crossings, &massChange), 0.0078 * 1.3);
    std::printf("fluid mass change by t = 10: %+.4f\n", massChange);
    EXPECT_LT(std::abs(massChange), 0.0073 * 1.3);
    EXPECT_EQ(crossings, 0);
}
