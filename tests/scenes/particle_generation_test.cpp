// The lattice generators (scenes/particle_generation.cpp) fill the store in parallel and in time linear in the
// particles: every block's positions are forLattice's, bit for bit and in its order, whatever the thread count (a
// container, a plain block, a union of boxes, an annulus; above and below the size where the threads start).
#include <gtest/gtest.h>

#include <omp.h>

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/scene_spec.hpp"

using namespace sph;
using namespace sph::scene_detail;

namespace {

template <int Dim>
void expectForLatticeOrder(const std::string& toml, const std::vector<std::string>& sets) {
    const Scene scene = parseScene(toml, "lattice", sets);
    const Spec spec = parseSpec(scene.table, scene.name);
    for (std::size_t k = 0; k < spec.blocks.size(); ++k) {
        const Block& b = spec.blocks[k];
        SCOPED_TRACE(b.path);
        std::vector<double> expected;
        forLattice(b, Dim, [&](const double* x) { expected.insert(expected.end(), x, x + Dim); });
        ASSERT_EQ(expected.size(), static_cast<std::size_t>(b.total) * Dim);
        for (const int threads : {1, 2}) {
            omp_set_num_threads(threads);
            Particles<Dim> p(static_cast<std::size_t>(b.total));
            for (const char* f : {"mass", "density", "smoothing_length"})
                p.addField(f, FieldKind::Scalar);
            p.addField(field::velocity, FieldKind::Vector);
            generate<Dim>(b, k, p, 0, false, spec.gravity, spec.fluid);
            std::size_t mismatches = 0;
            for (std::size_t i = 0; i < p.size(); ++i)
                for (int d = 0; d < Dim; ++d)
                    mismatches += p.data(field::position, d)[i] != expected[i * Dim + static_cast<std::size_t>(d)];
            EXPECT_EQ(mismatches, 0u) << threads << " thread(s)";
        }
    }
    omp_set_num_threads(2);
}

const char* kTank = R"([scene]
dimension = 3
end_time = 0.1
[time_step]
dt = 0.001
[[particles]]
lo = [0.0, 0.0, 0.0]
hi = [0.5, 0.5, 0.3]
spacing = 0.01
density = 1000.0
smoothing_length_factor = 1.3
[[particles]]
generator = "container"
lo = [0.0, 0.0, 0.0]
hi = [1.0, 0.6, 0.3]
spacing = 0.01
density = 1000.0
smoothing_length_factor = 1.3
walls = ["x_lo", "x_hi", "y_lo", "z_lo", "z_hi"]
boundary = "dynamic"
[[particles]]
boxes = [{lo = [2.0, 0.0, 0.0], hi = [2.3, 0.2, 0.1]}, {lo = [2.2, 0.1, 0.0], hi = [2.5, 0.4, 0.1]}]
spacing = 0.01
density = 1000.0
smoothing_length_factor = 1.3
[[passes]]
type = "equation_of_state"
eos = "tait"
c0 = 10.0
rho0 = 1000.0
[[passes]]
type = "continuity_density"
[[passes]]
type = "momentum"
)";

} // namespace

TEST(ParticleGeneration, LatticesAreForLatticesPointsInParallel) {
    expectForLatticeOrder<3>(kTank, {});                                                     // 75 000 + ~40 000
    expectForLatticeOrder<3>(kTank, {"particles.0.spacing=0.05", "particles.1.spacing=0.05", // below the threads
                                     "particles.2.spacing=0.05"});
}

TEST(ParticleGeneration, AnAnnulusKeepsTheLatticePointsBetweenItsRadii) {
    // A ring of the rubber rings' size on a finer lattice: the block keeps exactly the points of its bounding box's
    // lattice at inner <= r < outer (counted here by brute force), about pi (outer^2 - inner^2) / dx^2 of them, and
    // the parallel generator places them as forLattice does.
    const char* ring = R"([scene]
dimension = 2
end_time = 0.1
[time_step]
dt = 0.001
[[particles]]
lo = [-0.04, -0.04]
hi = [0.04, 0.04]
spacing = 0.0005
annulus = { centre = [0.0, 0.0], inner = 0.03, outer = 0.04 }
density = 1.0
smoothing_length_factor = 1.3
[[passes]]
type = "equation_of_state"
eos = "tait"
c0 = 10.0
[[passes]]
type = "continuity_density"
)";
    const Scene scene = parseScene(ring, "ring", {});
    const Spec spec = parseSpec(scene.table, scene.name);
    const Block& b = spec.blocks[0];
    std::int64_t inside = 0;
    for (int i = 0; i < 160; ++i)
        for (int j = 0; j < 160; ++j) {
            const double x = -0.04 + (i + 0.5) * 0.0005, y = -0.04 + (j + 0.5) * 0.0005, r2 = x * x + y * y;
            inside += r2 >= 0.03 * 0.03 && r2 < 0.04 * 0.04;
        }
    EXPECT_EQ(b.total, inside);
    // The lattice's count of an area A differs from A / dx^2 by the points along its boundary, O(perimeter / dx).
    const double area = 3.14159265358979 * (0.04 * 0.04 - 0.03 * 0.03) / (0.0005 * 0.0005);
    const double perimeter = 2 * 3.14159265358979 * (0.04 + 0.03) / 0.0005;
    EXPECT_NEAR(static_cast<double>(b.total), area, perimeter);
    expectForLatticeOrder<2>(ring, {});
}
