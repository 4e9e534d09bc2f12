// Bad input, one scene per row: each is refused before anything runs, and the message says what is wrong and where:
// the file and the line of the offending value (`bad.toml:LINE:`, from toml++'s source regions), its key path, the
// value, and what is allowed (or the nearest valid name for an unknown key). A scene the parser accepts but whose
// pipeline cannot run (a pass reading a field nothing provides) is refused by the Simulation, naming the pass, the
// field and the fix.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scenes/scene.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

// A valid 1-D gas scene; each case edits one line of it (or appends one).
const std::string kBase = R"([scene]
dimension = 1
end_time = 0.01

[kernel]
type = "cubic_spline"

[domain]
lo = [0.0]
hi = [1.0]

[time_step]
mode = "fixed"
dt = 0.001

[output]
every = 5

[[particles]]
generator = "lattice"
lo = [0.0]
hi = [1.0]
spacing = 0.01
density = 1.0
internal_energy = 1.0
smoothing_length = 0.02

[[passes]]
type = "summation_density"

[[passes]]
type = "equation_of_state"
gamma = 1.4

[[passes]]
type = "momentum"
artificial_viscosity = { alpha = 1.0, beta = 1.0 }

[[passes]]
type = "energy"
)";

struct BadScene {
    const char* name;
    std::string from, to;          // replace the line `from` of kBase by `to` ("" from: append `to`)
    const char* line;              // text of the offending line in the edited scene ("" = no line in the message)
    std::vector<const char*> says; // substrings of the message
};

std::string edit(const BadScene& c) {
    if (c.from.empty()) return kBase + c.to;
    const std::size_t at = kBase.find(c.from);
    EXPECT_NE(at, std::string::npos) << c.name << ": '" << c.from << "' is not a line of the base scene";
    std::string text = kBase;
    text.replace(at, c.from.size(), c.to);
    return text;
}

int lineNumber(const std::string& text, const std::string& line) {
    const std::size_t at = text.find(line);
    return at == std::string::npos ? -1 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

void PrintTo(const BadScene& c, std::ostream* os) {
    *os << c.name;
}

// The whole chain `sph run` goes through: load (parse, validate), build the particles, set up the simulation.
std::string refusal(const fs::path& file) {
    try {
        const Scene scene = loadScene(file);
        Simulation<1> sim(buildSetup<1>(scene));
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    return "(accepted)";
}

} // namespace

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, IsRefusedWithFileLineKeyAndReason) {
    const BadScene& c = GetParam();
    const fs::path dir = fs::temp_directory_path() / ("sph_bad_scene_" + std::to_string(::getpid()) + "_" + c.name);
    fs::create_directories(dir);
    const fs::path file = dir / "bad.toml";
    const std::string text = edit(c);
    std::ofstream(file) << text;
    const std::string message = refusal(file);
    fs::remove_all(dir);
    const std::size_t at = message.find("bad.toml");
    std::printf("%s: %s\n", c.name, message.substr(at == std::string::npos ? 0 : at).c_str());
    if (*c.line) {
        const int line = lineNumber(text, c.line);
        ASSERT_GT(line, 0) << c.name;
        EXPECT_NE(message.find("bad.toml:" + std::to_string(line) + ":"), std::string::npos)
            << "no file:line " << line << " in: " << message;
    }
    for (const char* s : c.says)
        EXPECT_NE(message.find(s), std::string::npos) << "'" << s << "' not in: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadSceneTest,
    ::testing::Values(
        // unknown keys, with the nearest valid name
        BadScene{"unknown_table",
                 "[kernel]",
                 "[kernal]",
                 "[kernal]",
                 {"unknown key 'kernal' at the top level; did you mean 'kernel'?"}},
        BadScene{"unknown_scene_key",
                 "dimension = 1",
                 "dimensions = 1",
                 "dimensions = 1",
                 {"unknown key 'dimensions' in [scene]; did you mean 'dimension'?"}},
        BadScene{"unknown_pass_key",
                 "gamma = 1.4",
                 "gama = 1.4",
                 "gama = 1.4",
                 {"unknown key 'gama' in passes[1]", "did you mean 'gamma'?"}},
        BadScene{"unknown_particles_key",
                 "spacing = 0.01",
                 "spacng = 0.01",
                 "spacng = 0.01",
                 {"unknown key 'spacng' in particles[0]", "did you mean 'spacing'?"}},
        BadScene{"unknown_time_step_key",
                 "dt = 0.001",
                 "dtt = 0.001",
                 "dtt = 0.001",
                 {"unknown key 'dtt' in [time_step]", "did you mean 'dt'?"}},
        BadScene{"unknown_output_key",
                 "every = 5",
                 "evry = 5",
                 "evry = 5",
                 {"unknown key 'evry' in [output]", "did you mean 'every'?"}},
        BadScene{"unknown_viscosity_key",
                 "artificial_viscosity = { alpha = 1.0, beta = 1.0 }",
                 "artificial_viscosity = { alpha = 1.0, betta = 1.0 }",
                 "betta",
                 {"unknown key 'betta' in passes[2].artificial_viscosity", "did you mean 'beta'?"}},
        // particle relaxation (engine/particle_relaxation.hpp)
        BadScene{"relaxation_steps_zero",
                 "",
                 "\n[relaxation]\nsteps = 0\n",
                 "steps = 0",
                 {"relaxation.steps = 0", "must be in [1, 1000000]"}},
        BadScene{"relaxation_coefficient_large",
                 "",
                 "\n[relaxation]\ncoefficient = 0.9\n",
                 "coefficient = 0.9",
                 {"relaxation.coefficient = 0.9", "must be in (0, 0.5]"}},
        BadScene{"relaxation_unknown_key",
                 "",
                 "\n[relaxation]\nstep = 10\n",
                 "step = 10",
                 {"unknown key 'step' in [relaxation]", "did you mean 'steps'?"}},
        BadScene{"relax_not_boolean",
                 "spacing = 0.01",
                 "spacing = 0.01\nrelax = 1",
                 "relax = 1",
                 {"particles[0].relax = 1", "expected"}},
        // wrong types
        BadScene{"dimension_string",
                 "dimension = 1",
                 "dimension = \"one\"",
                 "dimension = \"one\"",
                 {"scene.dimension = \"one\"", "expected an integer, got a string"}},
        BadScene{"end_time_string",
                 "end_time = 0.01",
                 "end_time = \"soon\"",
                 "end_time = \"soon\"",
                 {"scene.end_time = \"soon\"", "expected a number, got a string"}},
        BadScene{"spacing_array",
                 "spacing = 0.01",
                 "spacing = [0.01]",
                 "spacing = [0.01]",
                 {"particles[0].spacing = [ 0.01 ]", "expected a number, got an array"}},
        BadScene{"lo_wrong_length",
                 "lo = [0.0]\nhi = [1.0]\nspacing",
                 "lo = [0.0, 0.0]\nhi = [1.0]\nspacing",
                 "lo = [0.0, 0.0]",
                 {"particles[0].lo = [ 0.0, 0.0 ]", "expected an array of 1 number"}},
        BadScene{
            "kernel_type_number", "type = \"cubic_spline\"", "type = 3", "type = 3", {"kernel.type = 3", "string"}},
        BadScene{"atomic_string",
                 "every = 5",
                 "every = 5\natomic = \"yes\"",
                 "atomic = \"yes\"",
                 {"output.atomic = \"yes\"", "expected true or false, got a string"}},
        // a lattice cut to an annulus (a ring, a shell; an interval pair in 1-D)
        BadScene{"annulus_inner_not_below_outer",
                 "spacing = 0.01",
                 "spacing = 0.01\nannulus = { centre = [0.5], inner = 0.3, outer = 0.2 }",
                 "annulus = {",
                 {"particles[0].annulus.inner = 0.3", "must be in [0, outer = 0.2)"}},
        BadScene{"annulus_keeps_nothing",
                 "spacing = 0.01",
                 "spacing = 0.01\nannulus = { centre = [5.0], outer = 0.1 }",
                 "",
                 {"particles[0].annulus", "keeps no lattice point"}},
        BadScene{"annulus_unknown_key",
                 "spacing = 0.01",
                 "spacing = 0.01\nannulus = { radius = 0.1 }",
                 "annulus = {",
                 {"unknown key 'radius' in particles[0].annulus", "outer"}},
        BadScene{"annulus_on_random_block",
                 "generator = \"lattice\"\nlo = [0.0]\nhi = [1.0]\nspacing = 0.01",
                 "generator = \"random\"\nlo = [0.0]\nhi = [1.0]\ncount = 10\nannulus = { outer = 0.1 }",
                 "annulus = {",
                 {"unknown key 'annulus' in particles[0]"}},
        // unknown names in enumerations
        BadScene{"kernel_unknown",
                 "type = \"cubic_spline\"",
                 "type = \"cubic\"",
                 "type = \"cubic\"",
                 {"kernel.type = \"cubic\"", "cubic_spline"}},
        BadScene{"time_step_mode_unknown",
                 "mode = \"fixed\"",
                 "mode = \"sometimes\"",
                 "mode = \"sometimes\"",
                 {"time_step.mode = \"sometimes\"", "adaptive"}},
        BadScene{"pass_type_unknown",
                 "type = \"energy\"",
                 "type = \"energi\"",
                 "type = \"energi\"",
                 {"passes[3].type = \"energi\"", "energy"}},
        BadScene{"generator_unknown",
                 "generator = \"lattice\"",
                 "generator = \"grid\"",
                 "generator = \"grid\"",
                 {"particles[0].generator = \"grid\"", "lattice"}},
        BadScene{"search_unknown",
                 "",
                 "\n[search]\ntype = \"octree\"\n",
                 "type = \"octree\"",
                 {"search.type = \"octree\"", "sorted_cells"}},
        // out-of-range values
        BadScene{
            "dimension_4", "dimension = 1", "dimension = 4", "dimension = 4", {"scene.dimension = 4", "1, 2 or 3"}},
        BadScene{"end_time_negative",
                 "end_time = 0.01",
                 "end_time = -1.0",
                 "end_time = -1.0",
                 {"scene.end_time = -1", "> 0"}},
        BadScene{"h_zero",
                 "smoothing_length = 0.02",
                 "smoothing_length = 0.0",
                 "smoothing_length = 0.0",
                 {"particles[0].smoothing_length = 0", "> 0"}},
        BadScene{"h_negative",
                 "smoothing_length = 0.02",
                 "smoothing_length = -0.02",
                 "smoothing_length = -0.02",
                 {"particles[0].smoothing_length = -0.02", "> 0"}},
        BadScene{"mass_negative",
                 "density = 1.0",
                 "density = 1.0\nmass = -1.0",
                 "mass = -1.0",
                 {"particles[0].mass = -1", "> 0"}},
        BadScene{"density_negative",
                 "density = 1.0",
                 "density = -1.0",
                 "density = -1.0",
                 {"particles[0].density = -1", "> 0"}},
        BadScene{"gamma_one", "gamma = 1.4", "gamma = 1.0", "gamma = 1.0", {"passes[1].gamma = 1", "> 1"}},
        BadScene{"gamma_below_one", "gamma = 1.4", "gamma = 0.5", "gamma = 0.5", {"passes[1].gamma = 0.5", "> 1"}},
        BadScene{"dt_zero", "dt = 0.001", "dt = 0.0", "dt = 0.0", {"time_step.dt = 0", "> 0"}},
        BadScene{"cfl_one", "dt = 0.001", "dt = 0.001\ncfl = 1.0", "cfl = 1.0", {"time_step.cfl = 1", "< 1"}},
        BadScene{
            "spacing_zero", "spacing = 0.01", "spacing = 0.0", "spacing = 0.0", {"particles[0].spacing = 0", "> 0"}},
        BadScene{"viscosity_alpha_negative",
                 "artificial_viscosity = { alpha = 1.0, beta = 1.0 }",
                 "artificial_viscosity = { alpha = -1.0, beta = 1.0 }",
                 "alpha = -1.0",
                 {"passes[2].artificial_viscosity.alpha = -1", ">= 0"}},
        BadScene{"viscous_eta_negative",
                 "artificial_viscosity = { alpha = 1.0, beta = 1.0 }",
                 "artificial_viscosity = { alpha = 1.0, beta = 1.0 }\nviscous_eta = -0.1",
                 "viscous_eta = -0.1",
                 {"passes[2].viscous_eta = -0.1", ">= 0"}},
        BadScene{"viscous_eta_without_morris",
                 "artificial_viscosity = { alpha = 1.0, beta = 1.0 }",
                 "artificial_viscosity = { alpha = 1.0, beta = 1.0 }\nviscous_eta = 0.0",
                 "viscous_eta = 0.0",
                 {"passes[2].viscous_eta = 0", "viscous_form = \"morris\""}},
        BadScene{"output_every_negative", "every = 5", "every = -5", "every = -5", {"output.every = -5", ">= 0"}},
        BadScene{"checkpoint_every_negative",
                 "every = 5",
                 "every = 5\ncheckpoint_every = -1",
                 "checkpoint_every = -1",
                 {"output.checkpoint_every = -1", ">= 0"}},
        BadScene{"distributed_rebalance_at_one",
                 "",
                 "\n[distributed]\nrebalance_imbalance = 1.0\n",
                 "rebalance_imbalance = 1.0",
                 {"distributed.rebalance_imbalance = 1", "> 1"}},
        BadScene{"distributed_halo_margin_negative",
                 "",
                 "\n[distributed]\nhalo_margin = -0.1\n",
                 "halo_margin = -0.1",
                 {"distributed.halo_margin = -0.1", ">= 0"}},
        BadScene{"distributed_unknown_key",
                 "",
                 "\n[distributed]\nranks = 4\n",
                 "ranks = 4",
                 {"ranks", "rebalance_imbalance", "halo_margin"}},
        BadScene{"output_file_absolute",
                 "every = 5",
                 "every = 5\nfile = \"/tmp/run.h5\"",
                 "file = \"/tmp/run.h5\"",
                 {"output.file = \"/tmp/run.h5\"", "relative"}},
        BadScene{"health_negative",
                 "",
                 "\n[health]\nenergy_jump = -0.1\n",
                 "energy_jump = -0.1",
                 {"health.energy_jump = -0.1", ">= 0"}},
        // missing keys, a box the particles do not fit, a pipeline that cannot run, TOML syntax
        BadScene{"end_time_missing", "end_time = 0.01", "", "", {"scene.end_time", "max_steps"}},
        BadScene{"particles_outside_box",
                 "hi = [1.0]\n\n[time_step]",
                 "hi = [0.5]\n\n[time_step]",
                 "",
                 {"particles[0]", "domain", "0.5"}},
        BadScene{"pass_reads_missing_field",
                 "type = \"equation_of_state\"\ngamma = 1.4",
                 "type = \"summation_density\"",
                 "",
                 {"('momentum') reads 'pressure'", "add an equation_of_state pass before it"}},
        BadScene{"eulerian_not_last",
                 "[[passes]]\ntype = \"momentum\"",
                 "[[passes]]\ntype = \"eulerian\"\n\n[[passes]]\ntype = \"momentum\"",
                 "",
                 {"passes[2] (eulerian)", "make it the last pass", "'energy'"}},
        BadScene{"eulerian_without_continuity_density",
                 "",
                 "\n[[passes]]\ntype = \"eulerian\"\n",
                 "",
                 {"passes[4] (eulerian)", "add a continuity_density pass"}},
        BadScene{"eulerian_with_summation_density",
                 "type = \"energy\"\n",
                 "type = \"energy\"\n\n[[passes]]\ntype = \"continuity_density\"\n\n[[passes]]\ntype = \"eulerian\"\n",
                 "",
                 {"passes[0] (summation_density)", "use continuity_density alone"}},
        BadScene{"eulerian_with_xsph",
                 "type = \"summation_density\"\n\n[[passes]]\ntype = \"equation_of_state\"\ngamma = 1.4\n\n"
                 "[[passes]]\ntype = \"momentum\"\nartificial_viscosity = { alpha = 1.0, beta = 1.0 }\n\n"
                 "[[passes]]\ntype = \"energy\"\n",
                 "type = \"continuity_density\"\n\n[[passes]]\ntype = \"equation_of_state\"\ngamma = 1.4\n\n"
                 "[[passes]]\ntype = \"momentum\"\nartificial_viscosity = { alpha = 1.0, beta = 1.0 }\n\n"
                 "[[passes]]\ntype = \"energy\"\n\n[[passes]]\ntype = \"xsph\"\n\n[[passes]]\ntype = "
                 "\"eulerian\"\n",
                 "",
                 {"eulerian pass keeps the particles fixed", "'xsph_correction'"}},
        BadScene{"stress_points_without_stress_points",
                 "",
                 "\n[[passes]]\ntype = \"stress_points\"\n",
                 "",
                 {"passes[4] (stress_points)", "stress_points = true", "no stress points"}},
        BadScene{"stress_points_beside_momentum",
                 "",
                 "\n[[particles]]\nlo = [0.0]\nhi = [1.0]\nspacing = 0.1\noffset = 0.0\ndensity = 1.0\n"
                 "smoothing_length = 0.02\nstress_points = true\n\n[[passes]]\ntype = \"stress_points\"\n",
                 "",
                 {"passes[4] (stress_points)", "remove passes[2] ('momentum')"}},
        BadScene{"toml_syntax", "dt = 0.001", "dt = = 0.001", "dt = = 0.001", {"TOML syntax error"}}),
    [](const auto& info) { return std::string(info.param.name); });
