// libFuzzer target: the scene parser and validator (scenes/scene.hpp) on arbitrary text. The contract under test:
// any input either parses into a Scene or throws sph::Error (InvalidArgument with a message); nothing else may escape,
// crash or trip AddressSanitizer / UndefinedBehaviorSanitizer. A scene that parses must also survive the round trip
// through sceneToml(): the merged TOML `sph run` stores in every output file re-parses to the same scene.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "scenes/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    sph::Scene scene;
    try {
        scene = sph::parseScene(text, "fuzz");
    } catch (const sph::Error&) {
        return 0; // refused with a message: the expected outcome for almost every input
    }
    const std::string again = sph::sceneToml(scene);
    try {
        const sph::Scene back = sph::parseScene(again, "fuzz");
        if (back.name != scene.name || back.dimension != scene.dimension || sph::sceneToml(back) != again) {
            std::fprintf(stderr, "sceneToml round trip changed the scene:\n%s\n", again.c_str());
            std::abort();
        }
    } catch (const sph::Error& e) {
        std::fprintf(stderr, "sceneToml output does not re-parse: %s\n%s\n", e.what(), again.c_str());
        std::abort();
    }
    return 0;
}
