#pragma once
/// @file
/// @brief What the `sph` subcommands share: the exit codes, the bad-input error, printf-style formatting, the
/// description of a pass, building a simulation from a scene with its errors placed in the file, and the dispatch of a
/// scene's dimension to the templates.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "apps/progress.hpp"
#include "core/simd_isa.hpp"
#include "engine/particle_relaxation.hpp"
#include "engine/simulation.hpp"
#include "scenes/scene.hpp"

namespace sph::app {

inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitUnstable = 3;
inline constexpr int kExitInterrupted = 130; // 128 + SIGINT, the shell convention

/// Bad input (command line, scene, output location, checkpoint): reported, exit code 2.
struct BadInput : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// printf into a std::string.
template <class... Args>
std::string fmt(const char* format, Args... args) {
    const int n = std::snprintf(nullptr, 0, format, args...);
    std::string s(static_cast<std::size_t>(std::max(n, 0)) + 1, '\0');
    std::snprintf(s.data(), s.size(), format, args...);
    s.pop_back();
    return s;
}

inline std::string relaxationLine(const RelaxationReport& r) {
    return fmt("relaxed the particles in %d iteration(s): kernel-sum error (rms of sum_j V_j W_ij - 1) %.3g -> %.3g, "
               "largest shift %.3g h",
               r.steps, r.initialError, r.finalError, r.largestShift);
}

/// The build of the pair loops that runs, and why: "avx512 (the widest this CPU runs; SPH_PAIR_ISA ...)".
inline std::string pairLoopsLine() {
    const PairIsa isa = pairIsa();
    const char* asked = std::getenv("SPH_PAIR_ISA");
    if (!asked || !*asked || unknownPairIsaRequest())
        return fmt("%s (the widest build this CPU runs; SPH_PAIR_ISA = scalar, portable, avx2 or avx512 chooses one)",
                   pairIsaName(isa));
    if (std::string_view(asked) == pairIsaName(isa)) return fmt("%s (SPH_PAIR_ISA)", pairIsaName(isa));
    return fmt("%s (SPH_PAIR_ISA = %s, which this CPU cannot run)", pairIsaName(isa), asked);
}

/// "name (parameters)": each pass describes its own parameters.
inline std::string describePass(const Pass& pass) {
    const std::string params = std::visit([](const auto& p) { return p.describe(); }, pass);
    return std::string(passName(pass)) + (params.empty() ? "" : " (" + params + ")");
}

/// Builds the simulation, reporting its phases (particles, relaxation, first evaluation) when given a reporter.
/// @throws BadInput with the scene's name, and the pass's place in the file where the error names a pass
template <int Dim>
std::optional<Simulation<Dim>> makeSimulation(const Scene& scene, Phases* phases = nullptr) {
    try {
        auto setup = buildSetup<Dim>(scene, [&](std::string_view phase, double fraction) {
            if (!phases) return;
            if (fraction == 0)
                phases->begin(std::string(phase));
            else
                phases->progress(fraction);
        });
        if (phases) phases->begin("first evaluation");
        std::optional<Simulation<Dim>> sim(std::in_place, std::move(setup));
        if (phases) phases->done();
        return sim;
    } catch (const InvalidArgument& e) {
        // A pipeline error names "pass K (...)": place it in the file.
        const std::string_view what = e.what();
        std::size_t k = 0;
        if (what.starts_with("pass ") && std::sscanf(e.what(), "pass %zu ", &k) == 1)
            throw BadInput(passLocation(scene, k) + "scene '" + scene.name + "': " + e.what());
        // Already placed ("file:LINE: ..."): keep the place first.
        const std::size_t colon = what.find(": ");
        const std::string_view head = what.substr(0, colon);
        if (colon != std::string_view::npos && head.find(':') != std::string_view::npos && !head.empty() &&
            std::isdigit(static_cast<unsigned char>(head.back())))
            throw BadInput(std::string(what.substr(0, colon + 2)) + "scene '" + scene.name +
                           "': " + std::string(what.substr(colon + 2)));
        throw BadInput("scene '" + scene.name + "': " + e.what());
    } catch (const std::exception& e) {
        throw BadInput("scene '" + scene.name + "': " + e.what());
    }
}

/// Calls f(std::integral_constant<int, Dim>) for the scene's dimension.
template <class F>
int dispatchDimension(int dim, F&& f) {
    switch (dim) {
    case 1:
        return f(std::integral_constant<int, 1>{});
    case 2:
        return f(std::integral_constant<int, 2>{});
    case 3:
        return f(std::integral_constant<int, 3>{});
    }
    throw BadInput("dimension " + std::to_string(dim) + " is not 1, 2 or 3");
}

} // namespace sph::app
