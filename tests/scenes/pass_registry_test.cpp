// The pass registry: the pass types a scene may name are the alternatives of sph::Pass, each name parses into its
// own alternative, an unknown name is refused with the allowed ones, and every pass describes its parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/error.hpp"
#include "physics/pass.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_reader.hpp"
#include "tests/support/pass_scenes.hpp"

using namespace sph;
using namespace pass_scenes;

TEST(PassRegistry, NamesAreTheAlternativesDistinctAndInOrder) {
    ASSERT_EQ(kPassNames.size(), std::variant_size_v<Pass>);
    std::set<std::string_view> seen;
    forEachAlternative([&]<class P>(std::type_identity<P>, std::size_t i) {
        EXPECT_EQ(kPassNames[i], P::name);
        EXPECT_TRUE(seen.insert(P::name).second) << "two passes are named " << P::name;
        EXPECT_EQ(passName(Pass{P{}}), P::name);
    });
}

TEST(PassRegistry, EachNameSelectsExactlyItsAlternative) {
    forEachAlternative([&]<class P>(std::type_identity<P>, std::size_t) {
        int calls = 0;
        const bool found = visitPassType(P::name, [&]<class Q>(std::type_identity<Q>) {
            ++calls;
            EXPECT_TRUE((std::is_same_v<P, Q>)) << P::name << " selects " << Q::name;
        });
        EXPECT_TRUE(found);
        EXPECT_EQ(calls, 1) << P::name;
    });
    EXPECT_FALSE(visitPassType("no_such_pass", [](auto) { ADD_FAILURE() << "called for an unknown name"; }));
}

TEST(PassRegistry, EveryNameParsesIntoItsAlternative) {
    for (const std::string_view name : kPassNames) {
        SCOPED_TRACE(std::string(name));
        try {
            const auto setup = buildSetup<1>(parseScene(sceneWith(name), "registry"));
            ASSERT_FALSE(setup.passes.empty());
            EXPECT_EQ(passName(setup.passes.back()), name);
            EXPECT_EQ(setup.passes.back().index(),
                      static_cast<std::size_t>(std::ranges::find(kPassNames, name) - kPassNames.begin()));
        } catch (const Error& e) {
            ADD_FAILURE() << e.what();
        }
    }
}

TEST(PassRegistry, AnUnknownTypeIsRefusedWithTheAllowedNames) {
    try {
        (void)parseScene(sceneWith("no_such_pass"), "registry");
        ADD_FAILURE() << "an unknown pass type was accepted";
    } catch (const InvalidArgument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("passes[0].type = \"no_such_pass\": must be one of"), std::string::npos) << msg;
        for (const std::string_view name : kPassNames)
            EXPECT_NE(msg.find(std::string(name)), std::string::npos) << name << " missing from: " << msg;
    }
}

// sph info prints describe(): a pass with parameters names them ("key=value"), one without prints nothing.
TEST(PassRegistry, EveryPassDescribesItsParameters) {
    forEachAlternative([&]<class P>(std::type_identity<P>, std::size_t) {
        const std::string text = P{}.describe();
        if constexpr (std::is_empty_v<P>)
            EXPECT_EQ(text, "") << P::name;
        else
            EXPECT_NE(text.find('='), std::string::npos) << P::name << ": \"" << text << "\"";
    });
}

// The format reference (scenes/README.md) is checked against the schemas: every pass type has a row in the pass
// table, and every key its schema allows (for the equation of state, per eos) a row in the key table naming the pass.
TEST(PassRegistry, FormatReferenceListsEveryPassAndKey) {
    std::ifstream in(std::string(SPH_SOURCE_DIR) + "/scenes/README.md");
    ASSERT_TRUE(in) << "scenes/README.md";
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    auto cell = [](const std::string& row, int k) { // the k-th cell of a table row
        std::size_t b = 0;
        for (int c = 0; c <= k; ++c) {
            b = row.find('|', b);
            if (b == std::string::npos) return std::string();
            ++b;
        }
        const std::size_t e = row.find('|', b);
        return row.substr(b, e == std::string::npos ? std::string::npos : e - b);
    };
    for (const std::string_view name : kPassNames) {
        const std::string quoted = "`" + std::string(name) + "`";
        EXPECT_TRUE(
            std::ranges::any_of(lines, [&](const std::string& l) { return l.starts_with("| " + quoted + " |"); }))
            << name << ": no row in the pass table of scenes/README.md";
        std::vector<std::string> eos{""};
        if (name == EquationOfState::name) eos = {"ideal_gas", "tait", "isothermal"};
        for (const std::string& e : eos) {
            toml::table t{{"type", std::string(name)}};
            if (!e.empty()) t.insert("eos", e);
            for (const std::string_view key : scene_detail::passKeys(t)) {
                if (key == "type") continue;
                // A row whose first cell lists the key (alone or with others: "`alpha_min`, `alpha_max`").
                const std::string code = "`" + std::string(key) + "`";
                const bool listed = std::ranges::any_of(lines, [&](const std::string& l) {
                    return l.starts_with("| `") && cell(l, 0).find(code) != std::string::npos &&
                           cell(l, 1).find(quoted) != std::string::npos;
                });
                EXPECT_TRUE(listed) << name << (e.empty() ? "" : " (eos " + e + ")") << ": key '" << key
                                    << "' has no row naming the pass in the key table of scenes/README.md";
            }
        }
    }
}
