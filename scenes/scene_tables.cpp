/// @file
/// @brief The top-level tables of a scene ([scene], [kernel], [search], [domain], [integrator], [time_step],
/// [relaxation], [health], [output], [verification]) and parseSpec, which runs every stage in order.
#include "scenes/scene_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "core/error.hpp"
#include "scenes/scene_messages.hpp"
#include "scenes/scene_reader.hpp"

namespace sph::scene_detail {

void parseSceneTable(const toml::table& root, std::string_view defaultName, Spec& s) {
    const toml::node* n = root.get("scene");
    if (!n) throw InvalidArgument("missing required table [scene] (with at least dimension and end_time)");
    if (!n->as_table()) throw InvalidArgument("scene = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "scene", Kind::Scene);
    Scene& h = s.header;
    h.name = r.string("name", defaultName);
    r.check("name", !h.name.empty(), "must not be empty");
    h.description = r.string("description", "");
    const auto dim = r.optInteger("dimension");
    if (!dim) r.missing("dimension", "1, 2 or 3");
    r.check("dimension", *dim >= 1 && *dim <= 3, "must be 1, 2 or 3");
    h.dimension = static_cast<int>(*dim);
    h.maxSteps = r.integer("max_steps", 0);
    r.check("max_steps", h.maxSteps >= 0, "must be >= 0 (0 = unlimited)");
    if (const auto end = r.optNumber("end_time")) {
        positive(r, "end_time", *end);
        h.endTime = *end;
    } else if (h.maxSteps > 0) {
        h.endTime = kInf;
    } else {
        r.missing("end_time", "the simulated time to reach; or set a positive scene.max_steps");
    }
}

void parseKernel(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("kernel");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("kernel = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "kernel", Kind::Kernel);
    std::vector<std::string_view> names;
    for (KernelType k : allKernelTypes)
        names.push_back(kernelName(k));
    const std::string type = r.string("type", "cubic_spline");
    bool found = false;
    for (KernelType k : allKernelTypes)
        if (kernelName(k) == type) s.kernel = k, found = true;
    if (!found) r.fail("type", "must be one of " + joinNames(names) + suggestion(type, names));
    s.hsym = static_cast<HSymmetrisation>(r.choice("h_symmetrisation", kHSymmetrisationNames, "arithmetic_mean"));
}

void parseSearch(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("search");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("search = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "search", Kind::Search);
    s.search = static_cast<SearchType>(r.choice("type", kSearchNames, "sorted_cells"));
    s.verletSkin = r.number("verlet_skin", 0.0);
    nonNegative(r, "verlet_skin", s.verletSkin);
    const std::int64_t every = r.integer("reorder_every", 10);
    r.check("reorder_every", every >= 0 && every <= std::numeric_limits<int>::max(), "must be >= 0 (0 = never)");
    s.reorderEvery = static_cast<int>(every);
}

void parseDomain(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("domain");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("domain = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "domain", Kind::Domain);
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    const auto lo = r.optNumbers("lo", dim, kDimWhat);
    const auto hi = r.optNumbers("hi", dim, kDimWhat);
    if (!lo) r.missing("lo", "the lower corner, an array of " + std::to_string(dim) + " number(s)");
    if (!hi) r.missing("hi", "the upper corner, an array of " + std::to_string(dim) + " number(s)");
    s.hasDomain = true;
    s.lo = *lo;
    s.hi = *hi;
    s.periodic.assign(dim, false);
    if (const toml::node* p = r.find("periodic")) {
        if (const auto* b = p->as_boolean()) {
            s.periodic.assign(dim, b->get());
        } else {
            const toml::array* a = p->as_array();
            const std::string expect = "expected true, false or an array of " + std::to_string(dim) + " booleans";
            if (!a || a->size() != dim) r.fail("periodic", expect);
            for (std::size_t d = 0; d < dim; ++d) {
                const auto* b = (*a)[d].as_boolean();
                if (!b) r.fail("periodic", expect);
                s.periodic[d] = b->get();
            }
        }
    }
    for (std::size_t d = 0; d < dim; ++d) {
        r.check("hi", !std::isnan(s.lo[d]) && !std::isnan(s.hi[d]) && s.lo[d] < s.hi[d],
                "must exceed domain.lo on every axis (axis " + std::to_string(d) + ": lo = " + formatExact(s.lo[d]) +
                    ", hi = " + formatExact(s.hi[d]) + ")");
        if (s.periodic[d])
            r.check("periodic", std::isfinite(s.lo[d]) && std::isfinite(s.hi[d]),
                    "a periodic axis needs finite domain.lo and domain.hi (axis " + std::to_string(d) + ")");
    }
}

void parseIntegrator(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("integrator");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("integrator = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "integrator", Kind::Integrator);
    s.integrator = static_cast<IntegratorType>(r.choice("type", kIntegratorNames, "leap_frog"));
    s.adaptive.rtol = r.number("rtol", s.adaptive.rtol);
    positive(r, "rtol", s.adaptive.rtol);
    s.adaptive.atol = r.number("atol", s.adaptive.atol);
    positive(r, "atol", s.adaptive.atol);
}

void parseTimeStep(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("time_step");
    TimeStepPolicy& ts = s.timestep;
    if (!n)
        throw InvalidArgument("missing required table [time_step] (mode = \"fixed\" with dt, or mode = \"adaptive\")");
    if (!n->as_table())
        throw InvalidArgument("time_step = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "time_step", Kind::TimeStep);
    constexpr std::string_view modes[] = {"fixed", "adaptive"};
    ts.mode = static_cast<TimeStepMode>(r.choice("mode", modes, "fixed"));
    if (const auto dt = r.optNumber("dt")) {
        positive(r, "dt", *dt);
        ts.dt = *dt;
    } else if (ts.mode == TimeStepMode::Fixed) {
        r.missing("dt", "the fixed time step; or set time_step.mode = \"adaptive\"");
    }
    ts.cfl = r.number("cfl", ts.cfl);
    positive(r, "cfl", ts.cfl);
    // Courant-Friedrichs-Lewy: an explicit step must not carry a signal beyond one smoothing length (C < 1).
    r.check("cfl", ts.cfl < 1, "must be < 1 (the CFL condition of an explicit step; 0.1-0.4 is usual)");
    ts.force = r.number("force", ts.force);
    positive(r, "force", ts.force);
    ts.viscous = r.number("viscous", ts.viscous);
    positive(r, "viscous", ts.viscous);
    ts.dtMin = r.number("dt_min", 0.0);
    nonNegative(r, "dt_min", ts.dtMin);
    ts.dtMax = r.number("dt_max", kInf);
    r.check("dt_max", ts.dtMax > ts.dtMin, "must exceed time_step.dt_min = " + formatExact(ts.dtMin));
}

void parseRelaxation(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("relaxation");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("relaxation = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "relaxation", Kind::Relaxation);
    RelaxationSettings& x = s.relaxation;
    const std::int64_t steps = r.integer("steps", x.steps);
    r.check("steps", steps >= 1 && steps <= 1000000, "must be in [1, 1000000] (the most iterations)");
    x.steps = static_cast<int>(steps);
    x.coefficient = r.number("coefficient", x.coefficient);
    r.check("coefficient", x.coefficient > 0 && x.coefficient <= 0.5,
            "must be in (0, 0.5]: the shift per iteration, in units of h^2 grad C");
    x.tolerance = r.number("tolerance", x.tolerance);
    nonNegative(r, "tolerance", x.tolerance);
}

void parseHealth(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("health");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("health = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "health", Kind::Health);
    HealthChecks& h = s.health;
    h.energyJump = r.number("energy_jump", h.energyJump);
    nonNegative(r, "energy_jump", h.energyJump);
    h.dtCollapse = r.number("dt_collapse", h.dtCollapse);
    r.check("dt_collapse", h.dtCollapse >= 0 && h.dtCollapse < 1, "must be in [0, 1) (0 = off)");
    h.neighbourExplosion = r.number("neighbour_explosion", h.neighbourExplosion);
    r.check("neighbour_explosion", h.neighbourExplosion == 0 || h.neighbourExplosion > 1, "must be > 1 (0 = off)");
    h.neighbourCollapse = r.number("neighbour_collapse", h.neighbourCollapse);
    r.check("neighbour_collapse", h.neighbourCollapse >= 0 && h.neighbourCollapse < 1, "must be in [0, 1) (0 = off)");
    s.failOnWallCrossing = r.optBoolean("fail_on_wall_crossing").value_or(false);
}

void parseOutput(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("output");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("output = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "output", Kind::Output);
    OutputSettings& o = s.header.output;
    o.every = r.integer("every", 0);
    r.check("every", o.every >= 0, "must be >= 0 (0 = use output.interval)");
    o.interval = r.number("interval", 0.0);
    nonNegative(r, "interval", o.interval);
    if (o.every > 0 && o.interval > 0)
        r.fail("interval", "set only one of output.every (steps, here " + std::to_string(o.every) +
                               ") and output.interval (simulated time)");
    o.fields = r.optStrings("fields").value_or(std::vector<std::string>{});
    for (const auto& f : o.fields)
        r.check("fields", !f.empty(), "field names must not be empty");
    o.file = r.string("file", "run.h5");
    const std::filesystem::path file(o.file);
    r.check("file", !o.file.empty() && file.is_relative() && file.has_filename(),
            "must be a relative file name (it is placed inside the --out directory)");
    r.check("file", file.extension() != ".xmf", "must not end in .xmf (the XDMF sidecar gets that name)");
    r.check("file", file.extension() != ".snapshots",
            "must not end in .snapshots (the directory of the snapshot files gets that name)");
    r.check("file", file != "checkpoint.h5", "must not be checkpoint.h5 (the checkpoint's name)");
    o.checkpointEvery = r.integer("checkpoint_every", 0);
    r.check("checkpoint_every", o.checkpointEvery >= 0, "must be >= 0 (steps between checkpoints; 0 = none)");
    o.atomic = r.optBoolean("atomic").value_or(true);
}

void parseDistributed(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("distributed");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("distributed = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "distributed", Kind::Distributed);
    DistributedRunSettings& d = s.header.distributed;
    d.rebalanceImbalance = r.number("rebalance_imbalance", d.rebalanceImbalance);
    r.check("rebalance_imbalance", d.rebalanceImbalance > 1,
            "must be > 1 (the largest domain's work over the mean that cuts the partition again; 1.2 by default)");
    d.haloMargin = r.number("halo_margin", d.haloMargin);
    r.check("halo_margin", d.haloMargin >= 0,
            "must be >= 0 (the halo's reach beyond the search radius, as a share of it; 0.5 by default)");
}

void parseVerification(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("verification");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("verification = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    const Reader r(*n->as_table(), "verification", Kind::Verification);
    const auto rr = r.sub("riemann", Kind::Riemann);
    if (!rr) return;
    RiemannVerification v;
    auto state = [&](std::string_view side) {
        const auto st = rr->sub(side, Kind::RiemannState);
        if (!st) rr->missing(side, "a table { density = ..., velocity = ..., pressure = ... }");
        GasState g{};
        g.rho = st->requiredNumber("density", "the density of this side");
        positive(*st, "density", g.rho);
        g.u = st->number("velocity", 0.0);
        st->check("velocity", std::isfinite(g.u), "must be finite");
        g.p = st->requiredNumber("pressure", "the pressure of this side");
        nonNegative(*st, "pressure", g.p);
        return g;
    };
    v.left = state("left");
    v.right = state("right");
    v.x0 = rr->number("x0", 0.0);
    rr->check("x0", std::isfinite(v.x0), "must be finite");
    v.gamma = rr->number("gamma", s.idealGamma.value_or(1.4));
    rr->check("gamma", v.gamma > 1 && std::isfinite(v.gamma), "must be > 1");
    try {
        ExactRiemann solver(v.left, v.right, v.gamma);
        (void)solver;
    } catch (const std::exception& e) {
        throw InvalidArgument(rr->path() + ": the exact solver rejects these states: " + e.what());
    }
    s.header.verification.riemann = v;
}

Spec parseSpec(const toml::table& root, std::string_view defaultName) {
    Spec s;
    const Reader top(root, "", Kind::Root); // unknown top-level tables
    parseSceneTable(root, defaultName, s);
    parseKernel(root, s);
    parseSearch(root, s);
    parseDomain(root, s);
    parseIntegrator(root, s);
    parseTimeStep(root, s);
    parseHealth(root, s);
    parseRelaxation(root, s);
    parseOutput(root, s);
    parseDistributed(root, s);
    parsePasses(root, s); // before the particles: a pressure is converted with the ideal-gas gamma
    parseBlocks(root, s);
    completePasses(s);
    parseVerification(root, s);
    return s;
}

} // namespace sph::scene_detail
