// The pair passes on SIMD lanes over particles (physics/gas/gas_lanes.hpp: grad-h density and the gas force;
// physics/common/pair_lanes.hpp: summation density and the textbook momentum + energy): the
// AVX-512, AVX2 and portable builds must give the same bits, since each lane computes its particle's row in the scalar
// order and the lanes' operations are the IEEE ones. Checked where the lanes differ most from a plain loop: rows of
// different lengths in one block (a jittered cloud with open edges, a tube with walls), particle counts that leave the
// last block part empty, a periodic axis, every formulation and the conduction term. (Each build this CPU runs is
// compared; on a CPU without AVX2 only the portable one runs, and the test says so.)
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/simd_isa.hpp"
#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/gas_tube.hpp"
#include "tests/support/lattice.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

// Every field of every particle after `steps` steps of the setup, on the build asked for (Scalar: the scalar loops of
// the passes that have lanes).
template <int Dim, class Make>
std::vector<std::vector<double>> run(Make make, int steps, PairIsa isa) {
    forcePairIsa(isa);
    Simulation<Dim> sim(make());
    for (int k = 0; k < steps; ++k)
        sim.step();
    forcePairIsa(std::nullopt);
    std::vector<std::vector<double>> out;
    const auto& p = sim.particles();
    for (const auto& name : p.fieldNames())
        for (int c = 0; c < componentCount(p.kind(name), Dim); ++c)
            out.emplace_back(p.data(name, c), p.data(name, c) + p.size());
    return out;
}

// The builds of the lanes this CPU runs.
std::vector<PairIsa> laneBuilds() {
    std::vector<PairIsa> builds{PairIsa::Portable};
    for (PairIsa isa : {PairIsa::Avx2, PairIsa::Avx512})
        if (cpuRuns(isa)) builds.push_back(isa);
    return builds;
}

template <int Dim>
void expectSameColumns(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t f = 0; f < a.size(); ++f) {
        ASSERT_EQ(a[f].size(), b[f].size());
        EXPECT_EQ(std::memcmp(a[f].data(), b[f].data(), a[f].size() * sizeof(double)), 0) << "column " << f;
    }
}

// The lanes on every build against the scalar loops they replace.
template <int Dim, class Make>
void expectTheScalarLoopsBits(Make make, int steps) {
    const auto scalar = run<Dim>(make, steps, PairIsa::Scalar);
    for (PairIsa isa : laneBuilds()) {
        SCOPED_TRACE(pairIsaName(isa));
        expectSameColumns<Dim>(run<Dim>(make, steps, isa), scalar);
    }
}

// The passes without a scalar loop (the gas passes): every build against the portable one.
template <int Dim, class Make>
void expectSameBitsOnEveryBuild(Make make, int steps) {
    const auto builds = laneBuilds();
    const auto portable = run<Dim>(make, steps, PairIsa::Portable);
    for (std::size_t b = 1; b < builds.size(); ++b) {
        SCOPED_TRACE(pairIsaName(builds[b]));
        expectSameColumns<Dim>(run<Dim>(make, steps, builds[b]), portable);
    }
    if (builds.size() == 1) std::printf("[ note ] no AVX2 on this CPU: only the portable build ran\n");
}

// A 2-D gas cloud: a 21 x 21 lattice jittered by 0.3 dx (441 particles: the last block holds one), periodic in x and
// open in y, a shear and a compression in v, grad-h density, the ideal-gas EOS, the switch and the gas force.
SimulationSetup<2> cloud(GasFormulation formulation, double conductivity) {
    const int n = 21;
    const double dx = 1.0 / n, gamma = 1.4;
    SimulationSetup<2> s;
    s.particles = test::lattice2d(n, n, dx, 1.0, 1.2, 0.3);
    auto& p = s.particles;
    p.addField("internal_energy", FieldKind::Scalar);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.data("position", 0)[i], y = p.data("position", 1)[i];
        p.data("internal_energy")[i] = (1 + 0.5 * y) / (gamma * (gamma - 1));
        p.data("velocity", 0)[i] = 0.2 * (y - 0.5);
        p.data("velocity", 1)[i] = -0.3 * (y - 0.5) + 0.05 * x;
    }
    s.box = Box<2>::make({-0.5 * dx, -1.0}, {1.0 - 0.5 * dx, 2.0}, {true, false});
    GasForce force;
    force.alphaFromSwitch = true;
    force.formulation = formulation;
    force.gamma = gamma;
    force.conductivity = conductivity;
    s.passes = {GradhDensity{}, EquationOfState{EosType::IdealGas, gamma}, ViscositySwitch{}, force};
    s.timestep.mode = TimeStepMode::Adaptive;
    s.integrator = IntegratorType::VelocityVerlet;
    return s;
}

} // namespace

TEST(GasLanes, SodTubeGivesTheSameBitsOnEveryInstructionSet) {
    // 37 x 9 = 333 moving particles (the last block part empty) and the walls; rows shorter at the walls and across
    // the contact (8:1 in spacing).
    test::GasScheme scheme;
    scheme.viscositySwitch = true;
    expectSameBitsOnEveryBuild<1>([&] { return test::sodGas(37, scheme); }, 60);
    scheme.conductivity = 1.0; // the conduction term (velocity signal)
    expectSameBitsOnEveryBuild<1>([&] { return test::sodGas(37, scheme); }, 60);
}

TEST(GasLanes, JitteredCloudGivesTheSameBitsOnEveryInstructionSet) {
    expectSameBitsOnEveryBuild<2>([] { return cloud(GasFormulation::DensityEnergy, 0); }, 8);
    expectSameBitsOnEveryBuild<2>([] { return cloud(GasFormulation::DensityEnergy, 1.0); }, 8);
    expectSameBitsOnEveryBuild<2>([] { return cloud(GasFormulation::PressureEnergy, 0); }, 8);
    expectSameBitsOnEveryBuild<2>([] { return cloud(GasFormulation::PressureEnergy, 1.0); }, 8);
}

// The textbook scheme (summation density, momentum + energy with Monaghan's viscosity: physics/common/pair_lanes.hpp)
// on the shipped Sedov blast at 16^3 (4096 particles, h varying by the blast), in both pressure forms and with two h
// rules.
TEST(PairLanes, SedovBlastGivesTheSameBitsOnEveryInstructionSet) {
    for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
             {},
             {"kernel.h_symmetrisation=\"harmonic_mean\""},
             {"passes.3.form=\"average\"", "passes.4.form=\"average\"", "kernel.h_symmetrisation=\"max\""}}) {
        std::vector<std::string> sets = {"particles.0.spacing=0.0625", "particles.0.energy_deposit.radius=0.12"};
        sets.insert(sets.end(), extra.begin(), extra.end());
        const Scene scene = loadScene(sceneFile("sedov_3d"), sets);
        expectSameBitsOnEveryBuild<3>([&] { return buildSetup<3>(scene); }, 10);
    }
}

// The momentum pass alone and the transport velocity on lanes (physics/common/pair_lanes.hpp,
// physics/water/water_lanes.hpp) against their scalar loops, bit for bit, on both builds: the cavity
// (Morris viscosity with the no-slip walls' viscous_velocity, the background pressure and the extra stress, rows cut
// by four walls), the periodic Taylor-Green vortex with Morris viscosity, and with Monaghan's viscosity, the average
// pressure form and three h rules.
TEST(PairLanes, MomentumAndTransportVelocityGiveTheScalarLoopsBits) {
    for (const char* name : {"cavity_re100", "cavity_re100_edac"}) { // the second with edac
        const std::vector<std::string> sets = {"particles.0.spacing=0.05", "particles.1.spacing=0.05"};
        const Scene scene = loadScene(sceneFile(name), sets);
        expectTheScalarLoopsBits<2>([&] { return buildSetup<2>(scene); }, 20);
    }
    for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
             {},
             {"passes.2.artificial_viscosity.alpha=0.1", "passes.2.artificial_viscosity.beta=0.2",
              "kernel.h_symmetrisation=\"harmonic_mean\""},
             {"passes.2.form=\"average\"", "passes.2.artificial_viscosity.alpha=0.1",
              "kernel.h_symmetrisation=\"min\""},
             {"kernel.type=\"wendland_c4\"", "kernel.h_symmetrisation=\"max\""}}) {
        std::vector<std::string> sets = {"particles.0.spacing=0.05"};
        sets.insert(sets.end(), extra.begin(), extra.end());
        const Scene scene = loadScene(sceneFile("taylor_green_wcsph"), sets);
        expectTheScalarLoopsBits<2>([&] { return buildSetup<2>(scene); }, 20);
    }
}

// particle_shifting's row sums on lanes (physics/water/water_lanes.hpp) against its scalar loop: the shipped scene with
// and without the free-surface treatment.
TEST(PairLanes, ParticleShiftingGivesTheScalarLoopsBits) {
    for (const char* surface : {"false", "true"}) {
        const std::vector<std::string> sets = {"particles.0.spacing=0.05", "passes.3.spacing=0.05",
                                               std::string("passes.3.free_surface=") + surface};
        const Scene scene = loadScene(sceneFile("taylor_green_shifting"), sets);
        expectTheScalarLoopsBits<2>([&] { return buildSetup<2>(scene); }, 20);
    }
}

// wall_pressure's and eulerian's row sums on lanes (physics/water/water_lanes.hpp) against their scalar loops: the
// dam break's dummy walls (free slip; the rows of the walls only, from the first wall particle on), the Eulerian
// cavity (no-slip walls with the viscous velocity, and the convective pass) and the periodic Eulerian Taylor-Green
// vortex.
TEST(PairLanes, WallPressureAndEulerianGiveTheScalarLoopsBits) {
    {
        const Scene scene = loadScene(sceneFile("dam_break_2d"), {}); // as shipped: 2,120 particles
        expectTheScalarLoopsBits<2>([&] { return buildSetup<2>(scene); }, 30);
    }
    {
        const std::vector<std::string> sets = {"particles.0.spacing=0.05", "particles.1.spacing=0.05"};
        const Scene scene = loadScene(sceneFile("cavity_re100_eulerian"), sets);
        expectTheScalarLoopsBits<2>([&] { return buildSetup<2>(scene); }, 20);
    }
    {
        const std::vector<std::string> sets = {"particles.0.spacing=0.05"};
        const Scene scene = loadScene(sceneFile("taylor_green"), sets);
        expectTheScalarLoopsBits<2>([&] { return buildSetup<2>(scene); }, 20);
    }
}
