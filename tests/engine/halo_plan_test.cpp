// The halo plan (engine/halo_plan.hpp) against the thing it is for: one domain of a distributed run, emulated in one
// process. The particles left of a plane are the domain's own; those of the rest within reach of them are its halo;
// together they are a simulation of their own. Everything on its halo is garbage at the start of an evaluation, and
// the halo is brought up to date only at the plan's exchanges, only in the fields they name, from the whole store's
// evaluation at the same point (what the owning domain would send). Every owned particle must then come out of the
// evaluation with the whole store's values in every field. A field the plan forgot would leave garbage in some
// owned particle's rows: the test drops each exchanged field in turn and counts those the owned particles need.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/halo_plan.hpp"
#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace sph {
namespace {

template <int Dim>
using Store = Particles<Dim, double>;

struct Dropped {
    std::size_t exchange = static_cast<std::size_t>(-1);
    std::string field;
};

template <int Dim>
struct Domain {
    SimulationSetup<Dim> setup;     // the whole scene
    std::vector<Store<Dim>> at;     // the whole store at each exchange of one evaluation
    Store<Dim> after;               // ... and after it
    CarriedState state;             // the whole run's carried state (the last step's dt, which some passes read)
    std::vector<std::size_t> local; // the domain's particles (owned, then halo; moving, then fixed), whole indices
    std::vector<char> owned;        // per local particle
    std::vector<char> fixed;        // per local particle
};

template <int Dim>
Domain<Dim> split(const Scene& scene, int steps, int axis, double quantile) {
    Domain<Dim> d;
    d.setup = buildSetup<Dim>(scene);
    Simulation<Dim> whole(d.setup);
    for (int k = 0; k < steps; ++k) // a state in motion: at rest, some terms (the viscosity) read nothing
        whole.step();
    d.setup.particles = whole.particles();
    d.state = whole.carriedState();
    d.state.searchOrder.clear();
    whole.setHaloExchanger([&](std::size_t, Store<Dim>& p) { d.at.push_back(p); });
    whole.invalidate();
    d.after = whole.particles();

    const Store<Dim>& p = whole.particles();
    const std::size_t n = p.size(), moving = n - d.setup.boundaryCount;
    const auto x = p.component(field::position, axis);
    const auto h = p.component(field::smoothing_length);
    std::vector<double> xs(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(moving));
    const auto at = static_cast<std::size_t>(quantile * double(moving - 1));
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(at), xs.end());
    const double plane = xs[at];
    const double kappa = visitKernel<Dim>(d.setup.kernel, [](auto k) { return decltype(k)::kappa; });
    // A pair interacts within kappa times its h_ij, at most max(h_i, h_j) (times the room a pass needs for h to grow):
    // the halo is every particle that close to an owned one, and no more (a deeper halo computes some of its own rows
    // right and hides what the plan must send).
    const double scale = kappa * searchScaleOf(d.setup.passes) * (1 + 1e-9);
    const auto& box = d.setup.box;
    std::vector<char> own(n), halo(n, 0);
    for (std::size_t i = 0; i < n; ++i)
        own[i] = x[i] < plane;
    for (std::size_t j = 0; j < n; ++j) {
        if (own[j]) continue;
        for (std::size_t i = 0; i < n && !halo[j]; ++i) {
            if (!own[i]) continue;
            double r2 = 0;
            for (int a = 0; a < Dim; ++a) {
                const double dx =
                    box.minimumImage(p.component(field::position, a)[i] - p.component(field::position, a)[j], a);
                r2 += dx * dx;
            }
            const double reach = scale * std::max(h[i], h[j]);
            halo[j] = r2 < reach * reach;
        }
    }
    for (int pass = 0; pass < 2; ++pass) // moving particles first, the fixed ones last, each in the whole store's order
        for (std::size_t i = 0; i < n; ++i)
            if ((own[i] || halo[i]) && (i >= moving) == (pass == 1)) {
                d.local.push_back(i);
                d.owned.push_back(own[i]);
                d.fixed.push_back(i >= moving);
            }
    return d;
}

// The domain's own evaluation; returns the number of values of owned particles that differ from the whole store's
// by more than `tolerance` times the largest magnitude of their field among the owned particles (0: any difference).
template <int Dim>
std::size_t evaluateDomain(const Domain<Dim>& d, double tolerance, const Dropped& dropped = {}) {
    SimulationSetup<Dim> s = d.setup;
    std::vector<std::size_t> perm = d.local;
    std::vector<char> in(d.setup.particles.size(), 0);
    for (std::size_t i : d.local)
        in[i] = 1;
    for (std::size_t i = 0; i < in.size(); ++i)
        if (!in[i]) perm.push_back(i);
    s.particles.reorder(perm);
    s.particles.resize(d.local.size());
    s.boundaryCount = static_cast<std::size_t>(std::ranges::count(d.fixed, 1));
    Simulation<Dim> sub(s);
    sub.restore(s.particles, d.state);
    const HaloPlan& plan = sub.haloPlan();
    sub.setHaloExchanger([&](std::size_t k, Store<Dim>& p) { // p holds the mirror ghosts past d.local after k = 0
        // At the start, the owned particles hold the whole store's state (the domain's own construction evaluated it
        // once already, and an evaluation may write what the next reads: the smoothing length from the density), and
        // the halo garbage in every field, the positions too, until the exchanges bring them.
        if (k == 0)
            for (const std::string& f : p.fieldNames())
                for (int c = 0; c < componentCount(p.kind(f), Dim); ++c) {
                    auto v = p.component(f, c);
                    const auto state = d.at[0].component(f, c);
                    for (std::size_t i = 0; i < d.local.size(); ++i)
                        v[i] = d.owned[i] ? state[d.local[i]] : 1e3 * double(1 + (i + std::size_t(c)) % 7);
                }
        for (const HaloField& f : plan.exchanges[k].fields) {
            if (k == dropped.exchange && f.name == dropped.field) continue;
            for (int c = 0; c < componentCount(f.kind, Dim); ++c) {
                auto v = p.component(f.name, c);
                const auto from = d.at[k].component(f.name, c);
                for (std::size_t i = 0; i < d.local.size(); ++i)
                    if (!d.owned[i] && (!f.fixedOnly || d.fixed[i])) v[i] = from[d.local[i]];
            }
        }
    });
    sub.invalidate();
    std::size_t differ = 0;
    const Store<Dim>& p = sub.particles();
    for (const std::string& f : p.fieldNames())
        for (int c = 0; c < componentCount(p.kind(f), Dim); ++c) {
            const auto v = p.component(f, c);
            const auto want = d.after.component(f, c);
            double scale = 0, worst = 0;
            for (std::size_t i = 0; i < v.size(); ++i)
                if (d.owned[i]) scale = std::max(scale, std::abs(want[d.local[i]]));
            std::size_t here = 0;
            for (std::size_t i = 0; i < v.size(); ++i) {
                const double diff = std::abs(v[i] - want[d.local[i]]);
                if (d.owned[i] && (v[i] != want[d.local[i]])) worst = std::max(worst, diff);
                if (d.owned[i] && !(diff <= tolerance * scale)) ++here;
            }
            if (worst > 0 && dropped.field.empty())
                std::printf("[ differ   ] %s[%d]: largest difference %.3g (largest value %.3g), %zu beyond the bound\n",
                            f.c_str(), c, worst, scale, here);
            differ += here;
        }
    return differ;
}

struct Case {
    const char* scene;
    std::vector<std::string> sets;
    int steps = 50;                      // run before the evaluation compared: a state in motion
    int axis = 0;                        // the plane between the domains is normal to it,
    double quantile = 0.5;               // ... at this quantile of the moving particles' coordinate
    std::vector<std::string> unneeded{}; // fields the plan sends that no owned particle reads here (said why below)
    double tolerance = 0;                // 0: the same bits
    bool checkNeeded = true;             // drop each exchanged field in turn and count the owned values it changes
};

// Every owned value equals the whole store's (to the bit unless a tolerance is given); and every field the plan
// exchanges is needed (dropping it changes some owned value) or is listed as unneeded.
template <int Dim>
void expectThePlanSuffices(const Case& c) {
    SCOPED_TRACE(c.scene);
    const Domain<Dim> d = split<Dim>(loadScene(sceneFile(c.scene), c.sets), c.steps, c.axis, c.quantile);
    const std::size_t owned = static_cast<std::size_t>(std::ranges::count(d.owned, 1));
    ASSERT_GT(owned, 0u);
    ASSERT_LT(owned, d.local.size()) << "the domain has no halo";
    std::printf("[ halo     ] %s: %zu owned particles, %zu in the halo, of %zu\n", c.scene, owned,
                d.local.size() - owned, d.setup.particles.size());
    const HaloPlan plan = Simulation<Dim>(d.setup).haloPlan();
    ASSERT_EQ(d.at.size(), plan.exchanges.size()) << "the evaluation did not stop at every exchange of the plan";
    EXPECT_EQ(evaluateDomain(d, c.tolerance), 0u) << "owned particles' values differ from the whole store's";
    if (!c.checkNeeded) return;
    std::vector<std::string> needless;
    for (std::size_t k = 0; k < plan.exchanges.size(); ++k)
        for (const HaloField& f : plan.exchanges[k].fields) {
            std::size_t differ = 0;
            try {
                differ = evaluateDomain(d, c.tolerance, {k, f.name});
            } catch (const Error& e) { // garbage positions: the search refuses a particle outside the box
                std::printf("[ halo     ] %s: without %s at exchange %zu: %s\n", c.scene, f.name.c_str(), k, e.what());
                continue;
            }
            std::printf("[ halo     ] %s: without %s at exchange %zu, %zu owned values differ\n", c.scene,
                        f.name.c_str(), k, differ);
            if (differ == 0) needless.push_back(f.name);
        }
    EXPECT_EQ(needless, c.unneeded) << "fields the plan exchanges that no owned particle needs";
}

TEST(HaloPlan, WaterScenesDomainsGetTheWholeStoresBits) {
    expectThePlanSuffices<2>({"dam_break_2d", {}, 200});
    expectThePlanSuffices<2>({"hydrostatic_tank_2d", {}});
    // The wall pass sets the walls' sound speed too, and the plan sends every value a wall pass sets; the cavities'
    // momentum pass has no artificial viscosity, the one term that would read it.
    const std::vector<std::string> coarse = {"particles.0.spacing=0.05", "particles.1.spacing=0.05"};
    expectThePlanSuffices<2>({"cavity_re100", coarse, 50, 0, 0.5, {"sound_speed"}});
    expectThePlanSuffices<2>({"cavity_re100_edac", coarse, 50, 0, 0.5, {"sound_speed"}});
    // Periodic along the channel, split across it there: the flow is the same in every column, so a domain computes its
    // halo walls' values right from its own columns, and the wall values the plan sends make no difference (Couette
    // below too).
    expectThePlanSuffices<2>(
        {"poiseuille_2d", {}, 50, 0, 0.5, {"density", "pressure", "sound_speed", "viscous_velocity"}});
    expectThePlanSuffices<2>({"taylor_green", {}, 20});         // periodic, Eulerian
    expectThePlanSuffices<2>({"taylor_green_tvf_kgc", {}, 20}); // periodic, the corrected gradient, the extra stress
    expectThePlanSuffices<2>({"taylor_green_shifting", {}, 20});
    expectThePlanSuffices<2>({"cavity_re100_eulerian", coarse, 20, 0, 0.5, {"sound_speed"}});
    expectThePlanSuffices<2>({"hydrostatic_tank_2d_mirror", {}}); // mirror ghosts, made by the domain from its store
    expectThePlanSuffices<2>(
        {"couette_2d", {}, 50, 0, 0.5, {"density", "pressure", "sound_speed", "viscous_velocity"}});
}

TEST(HaloPlan, GasAndSolidScenesDomainsGetTheWholeStoresBits) {
    // The cells are sized by the store's largest h, and a domain's largest is not the whole store's; with the tube's
    // wall particles at the end of the store, a row near an end then lists them at another place among its moving
    // neighbours: the same terms in another order, a few ulps apart (a distributed run sizes its cells by the global
    // largest h). The bound is round-off of sums whose terms reach the largest value, 1e-13 of it.
    const std::vector<std::string> cells = {"search.type=\"sorted_cells\""}; // a Verlet list keeps an old row order
    // Only sufficiency here: the cubic support at h = dx reaches two halo particles, and dropping one field changes at
    // most a few owned values, none for most (measured; the gas scenes' necessity is shown by Sedov's blast below).
    expectThePlanSuffices<1>({"sod_gradh", cells, 50, 0, 0.5, {}, 1e-13, false});
    expectThePlanSuffices<1>({"sod_godunov", cells, 50, 0, 0.5, {}, 1e-13, false});
    expectThePlanSuffices<1>({"shock_tube_lecture", {}});
    expectThePlanSuffices<3>(
        {"sedov_3d", {"particles.0.spacing=0.0625", "particles.0.energy_deposit.radius=0.12"}, 10});
    expectThePlanSuffices<2>({"rubber_rings", {}});
    expectThePlanSuffices<1>({"rod_in_tension_stress_points", {}, 20}); // Dyka's stress points: an exchange inside
    expectThePlanSuffices<1>({"shock_tube_dsph", {}});
    expectThePlanSuffices<1>({"shock_tube_lecture_campbell", {}});
    expectThePlanSuffices<2>({"bar_in_tension", {}});
}

} // namespace
} // namespace sph
