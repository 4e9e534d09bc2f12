/// @file
/// @brief Scene parsing, validation and particle generation; the format is documented in scenes/README.md.
#include "scenes/scene.hpp"

#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "scenes/pass_parsing_helpers.hpp"
#include "scenes/scene_messages.hpp"
#include "scenes/scene_reader.hpp"
#include "scenes/scene_spec.hpp"

namespace sph {
using namespace scene_detail;
namespace {

// A whole document: top-level values, then [tables] and [[arrays of tables]], deeper tables inline.
std::string formatDocument(const toml::table& root) {
    std::string out;
    auto entries = [&](const toml::table& t) {
        for (auto&& [k, v] : t)
            out += formatKey(k.str()) + " = " + formatNode(v) + "\n";
    };
    for (auto&& [k, v] : root) {
        const auto* a = v.as_array();
        if (!v.is_table() && !(a && a->is_array_of_tables())) out += formatKey(k.str()) + " = " + formatNode(v) + "\n";
    }
    // The sections in the order of the format reference, then any others (which the parser would reject).
    std::vector<std::string_view> order = allowedKeys(Kind::Root, root);
    for (auto&& [k, v] : root)
        if (std::ranges::find(order, k.str()) == order.end()) order.push_back(k.str());
    for (const std::string_view k : order) {
        const toml::node* v = root.get(k);
        if (!v) continue;
        if (const auto* t = v->as_table()) {
            out += (out.empty() ? "[" : "\n[") + formatKey(k) + "]\n";
            entries(*t);
        } else if (const auto* a = v->as_array(); a && a->is_array_of_tables()) {
            for (const toml::node& e : *a) {
                out += (out.empty() ? "[[" : "\n[[") + formatKey(k) + "]]\n";
                entries(*e.as_table());
            }
        }
    }
    return out;
}

toml::table parseToml(std::string_view text, const std::string& source) {
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        const auto& src = e.source();
        throw InvalidArgument(source + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column) +
                              ": TOML syntax error: " + std::string(e.description()));
    }
}

Scene finishScene(toml::table table, std::string_view defaultName, std::span<const std::string> overrides) {
    Scene scene;
    scene.table = std::move(table);
    for (const std::string& o : overrides)
        applyOverride(scene.table, o);
    const Spec spec = parseSpec(scene.table, defaultName);
    scene.name = spec.header.name;
    scene.description = spec.header.description;
    scene.dimension = spec.header.dimension;
    scene.endTime = spec.header.endTime;
    scene.maxSteps = spec.header.maxSteps;
    scene.output = spec.header.output;
    scene.distributed = spec.header.distributed;
    scene.verification = spec.header.verification;
    return scene;
}

} // namespace

Scene parseScene(std::string_view tomlText, std::string_view defaultName, std::span<const std::string> overrides) {
    return finishScene(parseToml(tomlText, std::string(defaultName)), defaultName, overrides);
}

Scene loadScene(const std::filesystem::path& path, std::span<const std::string> overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InvalidArgument("cannot open scene file '" + path.string() + "'");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InvalidArgument("cannot read scene file '" + path.string() + "'");
    toml::table table = parseToml(text.str(), path.string());
    try {
        return finishScene(std::move(table), path.stem().string(), overrides);
    } catch (const InvalidArgument& e) {
        // "line N: ..." from a value of the file becomes "file:N: ..." (the compilers' form, which editors follow).
        const std::string_view what = e.what();
        if (what.starts_with("line ")) {
            const std::size_t colon = what.find(':');
            throw InvalidArgument(path.string() + ":" + std::string(what.substr(5, colon - 5)) +
                                  std::string(what.substr(colon)));
        }
        throw InvalidArgument(path.string() + ": " + e.what());
    }
}

std::string passLocation(const Scene& scene, std::size_t k) {
    const toml::node* passes = scene.table.get("passes");
    const toml::array* a = passes ? passes->as_array() : nullptr;
    return a && k < a->size() ? fileLineOf(&(*a)[k]) : "";
}

std::string sceneToml(const Scene& scene) {
    return formatDocument(scene.table);
}

namespace {

// Everything of the setup but the particles: the passes, kernel, search, integrator, time step, walls and box.
template <int Dim>
SimulationSetup<Dim> configure(const Scene& scene, const Spec& spec, const char* caller) {
    if (scene.dimension != Dim)
        throw InvalidArgument(std::string(caller) + "<" + std::to_string(Dim) + ">: scene '" + scene.name + "' is " +
                              std::to_string(scene.dimension) + "-D");
    SimulationSetup<Dim> setup;
    setup.scene = scene.name;
    setup.kernel = spec.kernel;
    setup.hsym = spec.hsym;
    setup.search = spec.search;
    setup.verletSkin = spec.verletSkin;
    setup.reorderEvery = spec.reorderEvery;
    setup.passes = spec.passes;
    setup.integrator = spec.integrator;
    setup.adaptive = spec.adaptive;
    setup.timestep = spec.timestep;
    setup.health = spec.health;
    setup.walls.failOnCrossing = spec.failOnWallCrossing;
    for (const Block& b : spec.blocks) // the containers' inner faces: the last line of defence
        if (b.container)
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
                if (b.container->walled[2 * d]) setup.walls.lo[d] = std::max(setup.walls.lo[d], b.container->lo[d]);
                if (b.container->walled[2 * d + 1]) setup.walls.hi[d] = std::min(setup.walls.hi[d], b.container->hi[d]);
            }
    for (const Block& b : spec.blocks) // mirror walls: the container's walled faces as planes
        if (b.wall == BoundaryKind::Mirror)
            for (int d = 0; d < Dim; ++d)
                for (int side = 0; side < 2; ++side)
                    if (b.container->walled[static_cast<std::size_t>(2 * d + side)])
                        setup.mirror.planes.push_back({d,
                                                       side == 0 ? b.container->lo[static_cast<std::size_t>(d)]
                                                                 : b.container->hi[static_cast<std::size_t>(d)],
                                                       side == 0, b.mirrorSlip});
    if (spec.hasDomain) {
        std::array<double, Dim> lo{}, hi{};
        std::array<bool, Dim> periodic{};
        for (int d = 0; d < Dim; ++d) {
            lo[d] = spec.lo[static_cast<std::size_t>(d)];
            hi[d] = spec.hi[static_cast<std::size_t>(d)];
            periodic[d] = spec.periodic[static_cast<std::size_t>(d)];
        }
        setup.box = Box<Dim>::make(lo, hi, periodic);
    }
    return setup;
}

} // namespace

template <int Dim>
SimulationSetup<Dim> describeSetup(const Scene& scene) {
    return configure<Dim>(scene, parseSpec(scene.table, scene.name), "describeSetup");
}

template <int Dim>
SimulationSetup<Dim> buildSetup(const Scene& scene, const PhaseCallback& onPhase) {
    const Spec spec = parseSpec(scene.table, scene.name);
    SimulationSetup<Dim> setup = configure<Dim>(scene, spec, "buildSetup");
    if (onPhase) onPhase("particles", 0);

    // Wall points: the blocks whose boundary a pass with points declares as its wallBoundary (repulsive_wall's) are
    // geometry of that pass, not particles; one set per boundary kind, shared by the passes.
    std::map<BoundaryKind, std::shared_ptr<std::vector<std::array<double, 3>>>> wallPoints;
    auto pointsOf = [&](BoundaryKind kind) {
        auto& points = wallPoints[kind];
        if (points) return points;
        points = std::make_shared<std::vector<std::array<double, 3>>>();
        for (std::size_t k = 0; k < spec.blocks.size(); ++k) {
            const Block& b = spec.blocks[k];
            if (b.wall != kind) continue;
            Particles<Dim> q(static_cast<std::size_t>(b.total));
            for (const char* f : {"mass", "density", "smoothing_length"})
                q.addField(f, FieldKind::Scalar);
            q.addField(field::velocity, FieldKind::Vector);
            generate<Dim>(b, k, q, 0, false, spec.gravity, spec.fluid);
            for (std::size_t i = 0; i < q.size(); ++i) {
                std::array<double, 3> x{0, 0, 0};
                for (int d = 0; d < Dim; ++d)
                    x[static_cast<std::size_t>(d)] = q.data(field::position, d)[i];
                points->push_back(x);
            }
        }
        return points;
    };
    for (auto& pass : setup.passes)
        std::visit(
            [&](auto& p) {
                using P = std::decay_t<decltype(p)>;
                if constexpr (requires {
                                  P::wallBoundary;
                                  p.points;
                              })
                    p.points = pointsOf(boundaryKind(P::wallBoundary));
            },
            pass);

    std::size_t total = 0;
    for (const Block& b : spec.blocks)
        if (b.wall != BoundaryKind::Repulsive) total += static_cast<std::size_t>(b.total);
    Particles<Dim> p(total);
    p.addField(field::mass, FieldKind::Scalar);
    p.addField(field::density, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    const bool energy = spec.anyEnergy || spec.idealGamma.has_value();
    if (energy) p.addField(field::internal_energy, FieldKind::Scalar);
    p.addField(field::smoothing_length, FieldKind::Scalar);
    // Moving particles first, then the fixed boundary blocks: the simulation keeps boundary particles at the end.
    std::vector<std::size_t> blockOrder;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t k = 0; k < spec.blocks.size(); ++k)
            if (spec.blocks[k].wall != BoundaryKind::Repulsive && spec.blocks[k].wall != BoundaryKind::Mirror &&
                spec.blocks[k].boundary == (pass == 1)) {
                blockOrder.push_back(k);
                if (pass == 1) setup.boundaryCount += static_cast<std::size_t>(spec.blocks[k].total);
            }
    std::size_t first = 0;
    for (const std::size_t k : blockOrder) {
        const Block& b = spec.blocks[k];
        generate<Dim>(b, k, p, first, energy, spec.gravity, spec.fluid);
        if (b.stressPoints) { // the second kind of particle of the stress_points pass
            p.addField(field::stress_point, FieldKind::Scalar);
            std::fill_n(p.data(field::stress_point) + first, b.total, 1.0);
        }
        // A periodic axis wraps the particles (the simulation does); a bounded one must hold them.
        if (spec.hasDomain) {
            const auto x = p.positions();
            for (std::size_t i = first; i < first + static_cast<std::size_t>(b.total); ++i)
                for (int d = 0; d < Dim; ++d) {
                    if (setup.box.periodic[d]) continue;
                    if (x[d][i] < setup.box.lo[d] || x[d][i] > setup.box.hi[d])
                        throw InvalidArgument(fileLineOf(b.node) + b.path + ": particle " + std::to_string(i - first) +
                                              " at x[" + std::to_string(d) + "] = " + formatExact(x[d][i]) +
                                              " lies outside the [domain] [" + formatExact(setup.box.lo[d]) + ", " +
                                              formatExact(setup.box.hi[d]) + "] on that (non-periodic) axis");
                }
        }
        first += static_cast<std::size_t>(b.total);
        if (onPhase)
            onPhase("particles", static_cast<double>(first) / static_cast<double>(std::max<std::size_t>(total, 1)));
    }
    // Packing: the relaxed blocks move (the others count in the kernel sum), then their fields are set again at the
    // new positions (a velocity field, the hydrostatic density).
    std::vector<char> movable(total, 0);
    first = 0;
    for (const std::size_t k : blockOrder) {
        if (spec.blocks[k].relax)
            std::fill_n(movable.begin() + static_cast<std::ptrdiff_t>(first), spec.blocks[k].total, char(1));
        first += static_cast<std::size_t>(spec.blocks[k].total);
    }
    if (std::ranges::find(movable, char(1)) != movable.end()) {
        if (onPhase) onPhase("relaxation", 0);
        std::function<void(double)> relaxed;
        if (onPhase) relaxed = [&](double f) { onPhase("relaxation", f); };
        setup.relaxation = relaxParticles<Dim>(p, movable, setup.box, spec.kernel, spec.hsym, spec.relaxation, relaxed);
        first = 0;
        for (const std::size_t k : blockOrder) {
            if (spec.blocks[k].relax)
                generate<Dim>(spec.blocks[k], k, p, first, energy, spec.gravity, spec.fluid, false);
            first += static_cast<std::size_t>(spec.blocks[k].total);
        }
    }
    setup.particles = std::move(p);
    return setup;
}

template SimulationSetup<1> describeSetup<1>(const Scene&);
template SimulationSetup<2> describeSetup<2>(const Scene&);
template SimulationSetup<3> describeSetup<3>(const Scene&);
template SimulationSetup<1> buildSetup<1>(const Scene&, const PhaseCallback&);
template SimulationSetup<2> buildSetup<2>(const Scene&, const PhaseCallback&);
template SimulationSetup<3> buildSetup<3>(const Scene&, const PhaseCallback&);

} // namespace sph
