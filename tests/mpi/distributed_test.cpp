// The distributed run (distributed/distributed_simulation.hpp) against one process, under mpirun on 1 to 4 ranks (ctest
// runs this file's tests as mpi_ranks_1 .. mpi_ranks_4). Every rank runs the distributed scene; rank 0 also runs it
// in one process (with reorder_every = 0: the domains keep their stores in id order, see the header) and compares the
// whole gathered store, every field of every particle, to the bit; every rank then agrees on the verdict.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "distributed/distributed_output.hpp"
#include "distributed/distributed_simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"
#include "kernels/kernel.hpp"
#include "physics/common/density.hpp"
#include "physics/pass.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace sph {
namespace {

int rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int ranks() {
    int r = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &r);
    return r;
}

// Rank 0's count, the same on every rank.
std::size_t shared(std::size_t v) {
    std::uint64_t x = v;
    MPI_Bcast(&x, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    return static_cast<std::size_t>(x);
}

template <int Dim>
Particles<Dim> byId(Particles<Dim> p) {
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.ids()[a] < p.ids()[b]; });
    p.reorder(order);
    return p;
}

// Values of `got` that differ from `want` in any bit (the ids and fields must match).
template <int Dim>
std::size_t differences(const Particles<Dim>& got, const Particles<Dim>& want) {
    if (got.size() != want.size() || got.fieldNames() != want.fieldNames())
        return std::max<std::size_t>(1, want.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
        differ += got.ids()[i] != want.ids()[i];
    for (const auto& name : want.fieldNames())
        for (int c = 0; c < componentCount(want.kind(name), Dim); ++c) {
            const auto a = got.component(name, c), b = want.component(name, c);
            std::size_t here = 0;
            double worst = 0;
            for (std::size_t i = 0; i < a.size(); ++i)
                if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0)
                    ++here, worst = std::max(worst, std::abs(a[i] - b[i]));
            if (here)
                std::printf("[ differ   ] %s[%d]: %zu values, the largest difference %.3g\n", name.c_str(), c, here,
                            worst);
            differ += here;
        }
    return differ;
}

struct Case {
    const char* scene;
    std::vector<std::string> sets;
    int steps;
    DistributedSettings settings{};
};

struct Outcome {
    std::size_t differ = 0, particles = 0;
    DistributedTraffic traffic;
    Totals totals, wholeTotals;
};

template <int Dim>
Outcome runBoth(const Case& c) {
    const Scene scene = loadScene(sceneFile(c.scene), c.sets);
    SimulationSetup<Dim> setup = buildSetup<Dim>(scene);
    setup.reorderEvery = 0;
    DistributedSimulation<Dim> distributed(setup, MPI_COMM_WORLD, c.settings);
    for (int k = 0; k < c.steps; ++k)
        distributed.step();
    Outcome o;
    o.traffic = distributed.traffic();
    o.totals = distributed.totals();
    const Particles<Dim> gathered = distributed.gather(0);
    if (rank() == 0) {
        Simulation<Dim> whole(setup);
        for (int k = 0; k < c.steps; ++k)
            whole.step();
        EXPECT_EQ(whole.time(), distributed.time());
        o.differ = differences(gathered, byId(whole.particles()));
        o.particles = whole.particles().size();
        o.wholeTotals = whole.totals();
        std::printf("[ ranks %d  ] %s, %d steps: %zu particles, %lld in halos, %lld rebuilds, %lld migrated, %lld "
                    "repartitions, %zu values differ\n",
                    ranks(), c.scene, c.steps, o.particles, static_cast<long long>(o.traffic.haloParticles),
                    static_cast<long long>(o.traffic.rebuilds), static_cast<long long>(o.traffic.migrated),
                    static_cast<long long>(o.traffic.rebalances), o.differ);
    }
    o.differ = shared(o.differ);
    o.particles = shared(o.particles);
    return o;
}

TEST(Distributed, DamBreak2DAsOneProcess) { // walls as fixed particles, a free surface, particles crossing domains
    DistributedSettings thin;
    thin.haloMargin = 0.02; // the domains rebuilt (and the particles migrating) within 60 steps
    const Outcome o = runBoth<2>({"dam_break_2d", {}, 60, thin});
    if (ranks() > 1) {
        EXPECT_GE(o.traffic.rebuilds, 2) << "the thin margin should need rebuilds within 60 steps";
    }
    EXPECT_EQ(o.differ, 0u);
    if (ranks() > 1) {
        EXPECT_GT(o.traffic.migrated, 0) << "no particle changed domain: the test proves no migration";
    }
}

TEST(Distributed, DamBreak3DAsShippedAsOneProcess) { // 3-D, 72,694 particles, 78 % of them wall particles
    const Outcome o = runBoth<3>({"dam_break_3d", {}, 10});
    EXPECT_EQ(o.differ, 0u);
}

TEST(Distributed, TaylorGreenPeriodicAsOneProcess) { // periodic on both axes: halos across the faces
    const Outcome o = runBoth<2>({"taylor_green", {}, 20});
    EXPECT_EQ(o.differ, 0u);
}

TEST(Distributed, MirrorWallsAsOneProcess) { // Liu's type II ghosts, made by each domain from its own store
    // A thin halo margin rebuilds the domains as the water settles: the ghosts are chosen again from the new stores.
    const Outcome o = runBoth<2>({"hydrostatic_tank_2d_mirror", {}, 200, DistributedSettings{1.2, 0.001}});
    EXPECT_EQ(o.differ, 0u);
    if (ranks() > 1) {
        EXPECT_GT(o.traffic.rebuilds, 0);
    }
}

TEST(Distributed, AdaptiveRungeKuttaAsOneProcess) {
    // adaptive_rk: every rank accepts, rejects and proposes the next step by the whole run's error estimate (the
    // largest over every owned value, reduced exactly), the halo rows left out of it.
    const Outcome dam = runBoth<2>({"dam_break_2d", {"integrator.type=\"adaptive_rk\""}, 60});
    EXPECT_EQ(dam.differ, 0u);
    const Outcome tube =
        runBoth<1>({"sod_gradh", {"integrator.type=\"adaptive_rk\"", "search.type=\"sorted_cells\""}, 40});
    EXPECT_EQ(tube.differ, 0u);
}

TEST(Distributed, SodTubeAsOneProcess) { // 1-D slabs, grad-h (h varies), the viscosity switch
    const Outcome o = runBoth<1>({"sod_gradh", {"search.type=\"sorted_cells\""}, 40});
    EXPECT_EQ(o.differ, 0u);
}

TEST(Distributed, SedovAsOneProcess) { // 3-D, h varying strongly after the blast
    const Outcome o = runBoth<3>(
        {"sedov_3d",
         {"particles.0.spacing=0.0625", "particles.0.energy_deposit.radius=0.12", "search.type=\"sorted_cells\""},
         10});
    EXPECT_EQ(o.differ, 0u);
}

TEST(Distributed, SedovAsShippedAsOneProcess) { // the multilevel cells: levels from the whole store's radii
    const Outcome o =
        runBoth<3>({"sedov_3d", {"particles.0.spacing=0.04", "particles.0.energy_deposit.radius=0.12"}, 10});
    EXPECT_EQ(o.differ, 0u);
}

TEST(Distributed, AFlowThatSweepsEveryParticleThroughTheDomainsAsOneProcess) {
    // The periodic gas cube advected diagonally (1.5, 1.1, 0.7) for 100 steps (t = 0.59: 0.9, 0.65 and 0.41 of the box
    // per axis), so every particle crosses the cuts of every axis: migration at every rebuild, across periodic faces
    // too. The state must be one process's to the bit, and the particles must have migrated more than once each.
    const Outcome o = runBoth<3>({"gas_lattice_3d", {"particles.0.velocity=[1.5, 1.1, 0.7]"}, 100});
    EXPECT_EQ(o.differ, 0u);
    if (ranks() > 1) {
        EXPECT_GT(o.traffic.migrated, static_cast<std::int64_t>(o.particles))
            << "fewer migrations than particles: the flow did not sweep them through the domains";
    }
}

TEST(Distributed, RepartitionKeepsTheResultAndTheTotals) {
    DistributedSettings eager;
    eager.rebalanceImbalance = 1.0001; // cut again at every rebuild the counts differ at all,
    eager.haloMargin = 0.02;           // ... which comes within 30 steps
    const Outcome o = runBoth<2>({"dam_break_2d", {}, 30, eager});
    EXPECT_EQ(o.differ, 0u);
    if (ranks() > 1) {
        EXPECT_GT(o.traffic.rebalances, 0);
    }
    if (rank() == 0) {
        // The totals are sums in another order (by rank, then by id within a rank): each differs from the single
        // process's by at most the round-off of two sums of n terms, 2 n eps times the sum of their magnitudes
        // (|m v| summed is at most sqrt(2 M K) by Cauchy-Schwarz).
        const double n = double(o.particles), eps = std::numeric_limits<double>::epsilon();
        const Totals& w = o.wholeTotals;
        EXPECT_NEAR(o.totals.mass, w.mass, 2 * n * eps * w.mass);
        for (std::size_t d = 0; d < 2; ++d)
            EXPECT_NEAR(o.totals.momentum[d], w.momentum[d], 2 * n * eps * std::sqrt(2 * w.mass * w.kinetic));
        EXPECT_NEAR(o.totals.energy(), w.energy(),
                    2 * n * eps * (w.kinetic + std::abs(w.internal) + std::abs(w.potential)));
    }
}

// A checkpoint written by some ranks, continued on others: the final state is the uninterrupted single process's.
// Written by ceil(P/2) ranks and continued on all P; written by all P and continued on one.
TEST(Distributed, ARestartOnAnotherRankCountContinuesBitForBit) {
    const Scene scene = loadScene(sceneFile("dam_break_2d"));
    SimulationSetup<2> setup = buildSetup<2>(scene);
    const int before = 40, after = 40, world = ranks(), me = rank();
    const std::string file = "sph_mpi_restart_" + std::to_string(world) + ".h5";
    const CheckpointInfo info{scene.name, "", "velocity_verlet"};
    auto write = [&](MPI_Comm comm) { // the first part of the run on comm; its rank 0 writes the checkpoint
        DistributedSimulation<2> sim(setup, comm);
        for (int k = 0; k < before; ++k)
            sim.step();
        writeCheckpoint(file, sim, info); // every rank of comm writes its share of the rows
    };
    auto resume = [&](MPI_Comm comm) { // the rest on comm, from the file; the whole store on comm's rank 0
        Checkpoint<2> c = readCheckpoint<2>(file);
        SimulationSetup<2> s = setup;
        s.particles = std::move(c.particles);
        DistributedSimulation<2> sim(std::move(s), c.state, comm);
        for (int k = 0; k < after; ++k)
            sim.step();
        return sim.gather(0);
    };
    Particles<2> reference;
    if (me == 0) {
        SimulationSetup<2> s = setup;
        s.reorderEvery = 0;
        Simulation<2> whole(std::move(s));
        for (int k = 0; k < before + after; ++k)
            whole.step();
        reference = byId(whole.particles());
    }
    const int half = (world + 1) / 2;
    MPI_Comm first = MPI_COMM_NULL, single = MPI_COMM_NULL;
    MPI_Comm_split(MPI_COMM_WORLD, me < half ? 0 : MPI_UNDEFINED, me, &first);
    MPI_Comm_split(MPI_COMM_WORLD, me == 0 ? 0 : MPI_UNDEFINED, me, &single);
    std::size_t differ[2] = {0, 0};
    if (first != MPI_COMM_NULL) write(first);
    MPI_Barrier(MPI_COMM_WORLD);
    const Particles<2> onAll = resume(MPI_COMM_WORLD);
    if (me == 0) differ[0] = differences(onAll, reference);
    MPI_Barrier(MPI_COMM_WORLD);
    write(MPI_COMM_WORLD);
    MPI_Barrier(MPI_COMM_WORLD);
    if (single != MPI_COMM_NULL) differ[1] = differences(resume(single), reference);
    if (me == 0) {
        std::printf("[ restart  ] dam_break_2d: written by %d rank(s), continued on %d: %zu values differ; written by "
                    "%d, continued on 1: %zu\n",
                    half, world, differ[0], world, differ[1]);
        std::remove(file.c_str());
    }
    EXPECT_EQ(shared(differ[0]), 0u);
    EXPECT_EQ(shared(differ[1]), 0u);
    for (MPI_Comm* c : {&first, &single})
        if (*c != MPI_COMM_NULL) MPI_Comm_free(c);
}

// Halo correctness against brute force, as the issue asks: at each check, every rank's owned particles, their
// domain's ids (owned and halo) and the rows' lengths of the last search are gathered on rank 0, with the whole
// store. Every particle of the whole store within reach (s kappa max(h_i, h_j), the minimum image on a periodic axis)
// of an owned particle must be in that rank's domain (brute force over every pair), and the length of every owned
// row must be the one-process row's (the same search, stepped alike).
template <int Dim>
void expectTheHaloHoldsEveryNeighbour(const char* sceneName, std::vector<std::string> sets, int checks, int stride,
                                      DistributedSettings settings = {}) {
    const Scene scene = loadScene(sceneFile(sceneName), sets);
    SimulationSetup<Dim> setup = buildSetup<Dim>(scene);
    setup.reorderEvery = 0;
    const double reach =
        visitKernel<Dim>(setup.kernel, [](auto k) { return decltype(k)::kappa; }) * searchScaleOf(setup.passes);
    DistributedSimulation<Dim> sim(setup, MPI_COMM_WORLD, settings);
    std::optional<Simulation<Dim>> whole;
    if (rank() == 0) whole.emplace(setup);
    std::size_t missing = 0, lengths = 0, rows = 0, pairs = 0;
    for (int check = 0; check < checks; ++check) {
        for (int k = 0; k < stride; ++k) {
            sim.step();
            if (whole) whole->step();
        }
        // This rank's domain: every id, the owned ones marked, the owned rows' lengths.
        const Particles<Dim>& p = sim.domain().particles();
        const auto halo = sim.domain().haloMarks();
        std::vector<std::int64_t> mine; // (id, owned, row length) triples
        for (std::size_t i = 0; i < p.size(); ++i) {
            const bool owned = halo.empty() || !halo[i];
            mine.insert(mine.end(), {p.ids()[i], owned ? 1 : 0,
                                     owned ? static_cast<std::int64_t>(sim.domain().neighbourCount(i)) : 0});
        }
        const int count = static_cast<int>(mine.size());
        std::vector<int> counts(static_cast<std::size_t>(ranks())), at(counts.size());
        MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
        std::vector<std::int64_t> all;
        if (rank() == 0) {
            std::partial_sum(counts.begin(), counts.end() - 1, at.begin() + 1);
            all.resize(static_cast<std::size_t>(at.back() + counts.back()));
        }
        MPI_Gatherv(mine.data(), count, MPI_INT64_T, all.data(), counts.data(), at.data(), MPI_INT64_T, 0,
                    MPI_COMM_WORLD);
        const Particles<Dim> state = sim.gather(0); // the owners' values: the current positions and h, in id order
        if (rank() != 0) continue;
        const Particles<Dim> serial = byId(whole->particles());
        std::vector<std::size_t> serialRow(serial.size()); // the one-process row length, by place in id order
        {
            std::vector<std::size_t> place(whole->particles().size());
            std::iota(place.begin(), place.end(), std::size_t{0});
            std::sort(place.begin(), place.end(), [&](std::size_t a, std::size_t b) {
                return whole->particles().ids()[a] < whole->particles().ids()[b];
            });
            for (std::size_t k = 0; k < place.size(); ++k)
                serialRow[k] = whole->neighbourCount(place[k]);
        }
        const auto x = state.positions();
        const double* h = state.data(field::smoothing_length);
        auto indexOf = [&](std::int64_t id) { // ids are 0 .. N-1 in these scenes: the place in id order
            return static_cast<std::size_t>(id);
        };
        for (int q = 0; q < ranks(); ++q) {
            const std::int64_t* t = all.data() + at[static_cast<std::size_t>(q)];
            const std::size_t n = static_cast<std::size_t>(counts[static_cast<std::size_t>(q)]) / 3;
            std::vector<char> inDomain(state.size(), 0);
            for (std::size_t k = 0; k < n; ++k)
                inDomain[indexOf(t[3 * k])] = 1;
            for (std::size_t k = 0; k < n; ++k) {
                if (!t[3 * k + 1]) continue;
                const std::size_t i = indexOf(t[3 * k]);
                ++rows;
                lengths += static_cast<std::size_t>(t[3 * k + 2]) != serialRow[i];
                for (std::size_t j = 0; j < state.size(); ++j) {
                    double r2 = 0;
                    for (int d = 0; d < Dim; ++d) {
                        const double dx = setup.box.minimumImage(x[d][i] - x[d][j], d);
                        r2 += dx * dx;
                    }
                    const double r = reach * std::max(h[i], h[j]);
                    if (r2 >= r * r) continue;
                    ++pairs;
                    missing += !inDomain[j];
                }
            }
        }
    }
    if (rank() == 0)
        std::printf("[ halo     ] %s on %d rank(s), %d checks: %zu owned rows, %zu neighbour pairs within reach, %zu "
                    "outside the domain, %zu row lengths differ from one process's\n",
                    sceneName, ranks(), checks, rows, pairs, missing, lengths);
    EXPECT_EQ(shared(missing), 0u) << sceneName;
    EXPECT_EQ(shared(lengths), 0u) << sceneName;
    EXPECT_GT(shared(pairs), shared(rows)) << sceneName << ": the brute force found no pairs";
}

TEST(Distributed, TheHaloHoldsEveryNeighbourOfEveryOwnedParticle) {
    // Walls and a free surface, rebuilt often (a thin margin); periodic axes; 1-D slabs with h varying (grad-h).
    expectTheHaloHoldsEveryNeighbour<2>("dam_break_2d", {}, 4, 15, DistributedSettings{1.2, 0.02});
    expectTheHaloHoldsEveryNeighbour<2>("taylor_green", {}, 3, 5);
    expectTheHaloHoldsEveryNeighbour<1>("sod_gradh", {"search.type=\"sorted_cells\""}, 4, 10);
}

// The ranks write together the files one process writes: the snapshots and the checkpoint of the gathered store, every
// value to the bit, in id order; each rank holds its share of the ids only (N / P of ids 0 .. N-1).
TEST(Distributed, TheRanksWriteTheFilesOneProcessWrites) {
    const Scene scene = loadScene(sceneFile("dam_break_2d"));
    const int world = ranks(), me = rank();
    DistributedSimulation<2> sim(buildSetup<2>(scene), MPI_COMM_WORLD);
    const std::string run = "sph_mpi_output_" + std::to_string(world) + ".h5";
    const std::string checkpoint = "sph_mpi_output_checkpoint_" + std::to_string(world) + ".h5";
    DistributedSnapshotWriter<2> writer(run, RunInfo{scene.name, "wendland_c2", {}, {}}, MPI_COMM_WORLD, false);
    std::vector<Particles<2>> wanted;
    for (int k = 0; k < 3; ++k) { // the start, after 10 and after 20 steps
        if (k > 0)
            for (int s = 0; s < 10; ++s)
                sim.step();
        const IdShare<2> share = shareById(sim);
        const std::size_t n = share.total, most = (n + static_cast<std::size_t>(world) - 1) / world;
        EXPECT_LE(share.rows.size(), most) << "rank " << me << " holds more than its share of the ids";
        for (std::size_t i = 0; i < share.rows.size(); ++i)
            EXPECT_EQ(share.rows.ids()[i], static_cast<std::int64_t>(share.first + i)) << "rank " << me;
        writer.write(sim);
        wanted.push_back(sim.gather(0));
    }
    const CheckpointInfo info{scene.name, "identity", "velocity_verlet"};
    writeCheckpoint(checkpoint, sim, info);
    const CarriedState state = sim.carriedState();
    std::size_t differ = 0, misplaced = 0;
    if (me == 0) {
        ASSERT_EQ(snapshotCountInFile(run), 3u);
        for (std::size_t k = 0; k < wanted.size(); ++k) {
            const Particles<2> got = readSnapshot<2, double>(run, k);
            for (std::size_t i = 0; i < got.size(); ++i)
                misplaced += got.ids()[i] != static_cast<std::int64_t>(i);
            differ += differences(got, wanted[k]);
        }
        const Checkpoint<2> c = readCheckpoint<2>(checkpoint);
        differ += differences(c.particles, wanted.back());
        EXPECT_EQ(c.info.sceneIdentity, "identity");
        EXPECT_EQ(c.state.steps, state.steps);
        EXPECT_EQ(std::memcmp(&c.state.time, &state.time, sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(&c.state.lastDt, &state.lastDt, sizeof(double)), 0);
        EXPECT_EQ(c.state.evaluations, state.evaluations);
        std::printf("[ output   ] dam_break_2d on %d rank(s): 3 snapshots and a checkpoint, %zu values differ from "
                    "the gathered store's, %zu rows out of id order\n",
                    world, differ, misplaced);
        std::filesystem::remove(checkpoint);
        for (const char* extension : {".h5", ".xmf", ".snapshots"})
            std::filesystem::remove_all(std::filesystem::path(run).replace_extension(extension));
    }
    EXPECT_EQ(shared(differ), 0u);
    EXPECT_EQ(shared(misplaced), 0u);
}

TEST(Distributed, RefusesWhatItCannotDoOnEveryRank) { // mirror walls with multilevel cells
    const Scene scene = loadScene(sceneFile("hydrostatic_tank_2d_mirror"),
                                  std::vector<std::string>{"search.type=\"multilevel_cells\""});
    EXPECT_THROW((DistributedSimulation<2>(buildSetup<2>(scene), MPI_COMM_WORLD)), InvalidArgument);
}

TEST(Distributed, AVerletListAndAKdTreeRunAsSortedCellsAndSaySo) { // sod_gradh as shipped: a Verlet list
    for (const char* type : {"verlet_list", "kd_tree"}) {
        const Scene scene =
            loadScene(sceneFile("sod_gradh"), std::vector<std::string>{"search.type=\"" + std::string(type) + "\""});
        DistributedSimulation<1> sim(buildSetup<1>(scene), MPI_COMM_WORLD);
        ASSERT_EQ(sim.notes().size(), 1u) << type;
        EXPECT_NE(sim.notes()[0].find("\"" + std::string(type) + "\" runs as \"sorted_cells\""), std::string::npos)
            << sim.notes()[0];
        EXPECT_EQ(sim.domain().setup().search, SearchType::SortedCells) << type;
    }
}

// Rank 0's first owned particle in its domain's store, writable: where a test plants a fault on that rank alone.
template <int Dim>
std::pair<Particles<Dim>*, std::size_t> firstOwned(const DistributedSimulation<Dim>& sim) {
    auto& p = const_cast<Simulation<Dim>&>(sim.domain()).particles();
    const auto halo = sim.domain().haloMarks();
    std::size_t i = 0;
    while (!halo.empty() && halo[i])
        ++i;
    return {&p, i};
}

// The message of the HealthCheckFailed the next step throws ("" if it does not).
template <int Dim>
std::string nextStepFailure(DistributedSimulation<Dim>& sim) {
    try {
        sim.step();
    } catch (const HealthCheckFailed& e) {
        return e.what();
    }
    return {};
}

TEST(Distributed, APositionOneRankCannotSearchStopsEveryRank) {
    // On rank 0 only, a particle far outside the box: its search would refuse it in the middle of an evaluation,
    // while the other ranks wait at the next exchange. Every rank must stop with the error instead (a hang here is
    // ended by ctest's time-out, a failure).
    DistributedSimulation<2> sim(buildSetup<2>(loadScene(sceneFile("dam_break_2d"))), MPI_COMM_WORLD);
    sim.step();
    if (rank() == 0) {
        const auto [p, i] = firstOwned(sim);
        p->component(field::position, 1)[i] = 1e3;
    }
    const std::string message = nextStepFailure(sim);
    EXPECT_NE(message.find("outside"), std::string::npos) << "rank " << rank() << ": " << message;
}

TEST(Distributed, APassThatFailsOnOneRankStopsEveryRank) {
    // On rank 0 only, the leftmost gas particle of the Sod tube (far from every other domain, so in no halo) gets a
    // non-finite mass: the grad-h density's Newton-Raphson cannot converge for it, and the pass throws inside the
    // evaluation, on rank 0 alone, while the others go on to the next exchange. Every rank must stop with rank 0's
    // error (the step names the non-finite mass as the likely cause). Without the agreement at the exchanges
    // (failedElsewhere) the other ranks wait there: a hang, ended by ctest's time-out.
    const Scene scene = loadScene(sceneFile("sod_gradh"), std::vector<std::string>{"search.type=\"sorted_cells\""});
    DistributedSimulation<1> sim(buildSetup<1>(scene), MPI_COMM_WORLD);
    sim.step();
    if (rank() == 0) {
        const auto [p, i] = firstOwned(sim);
        p->component(field::mass, 0)[i] = std::numeric_limits<double>::quiet_NaN();
    }
    const std::string message = nextStepFailure(sim);
    EXPECT_NE(message.find("non-finite mass"), std::string::npos) << "rank " << rank() << ": " << message;
    if (ranks() > 1) {
        EXPECT_NE(message.find("rank 0 of"), std::string::npos) << "rank " << rank() << ": " << message;
    }
}

TEST(Distributed, MoreRanksThanParticlesIsRefusedOnEveryRank) {
    // Two particles of a 1-D gas: on one or two ranks a run; on more, some rank's domain is empty.
    SimulationSetup<1> setup;
    setup.particles = Particles<1>(2);
    for (std::string_view f : {field::mass, field::smoothing_length})
        setup.particles.addField(f, FieldKind::Scalar);
    for (std::size_t i = 0; i < 2; ++i) {
        setup.particles.component(field::position)[i] = double(i);
        setup.particles.component(field::mass)[i] = 1;
        setup.particles.component(field::smoothing_length)[i] = 1;
    }
    setup.passes = {SummationDensity{}};
    if (ranks() <= 2) {
        EXPECT_NO_THROW((DistributedSimulation<1>(setup, MPI_COMM_WORLD)));
        return;
    }
    try {
        DistributedSimulation<1> sim(setup, MPI_COMM_WORLD);
        ADD_FAILURE() << "2 particles on " << ranks() << " ranks were not refused";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("run on fewer ranks"), std::string::npos) << e.what();
    }
}

TEST(Distributed, AnUnstableRunStopsEveryRankWithOneMessage) {
    // The lecture's tube at 6x its stable step: the energy check fails within a few steps (HealthChecks).
    const Scene scene = loadScene(sceneFile("shock_tube_liu"), std::vector<std::string>{"time_step.dt=0.03"});
    DistributedSimulation<1> sim(buildSetup<1>(scene), MPI_COMM_WORLD);
    std::string message;
    for (int k = 0; k < 40 && message.empty(); ++k)
        try {
            sim.step();
        } catch (const HealthCheckFailed& e) {
            message = e.what();
        }
    ASSERT_FALSE(message.empty()) << "the run did not fail";
    std::uint64_t length = message.size(), least = 0, most = 0;
    MPI_Allreduce(&length, &least, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(&length, &most, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
    EXPECT_EQ(least, most) << "the ranks stopped with different messages";
    if (rank() == 0) std::printf("[ failure  ] %s\n", message.c_str());
}

} // namespace
} // namespace sph

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    if (sph::rank() != 0) { // one rank reports; every rank asserts
        auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
    }
    const int failed = RUN_ALL_TESTS();
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return any;
}
