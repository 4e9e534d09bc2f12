/// @file
/// @brief Cross-pass rules: what the passes take from the rest of the scene (c0 = "auto", the walls' equation of state
/// and gravity) and the checks between passes and wall blocks.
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

// What the passes take from the rest of the scene: c0 = "auto" of a Tait equation of state (10 x the largest expected
// speed: sqrt(2 g H) of the fluid's height H under gravity, or the fastest initial velocity), the equation of state
// and gravity of the wall and diffusion passes, the wall points' spacing as the repulsive range; and the checks that
// every wall block has its pass and every wall pass its blocks.
void completePasses(Spec& s) {
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    auto has = [&](BoundaryKind k) {
        return std::ranges::any_of(s.blocks, [&](const Block& b) { return b.wall == k; });
    };
    auto firstBlock = [&](BoundaryKind k) {
        return *std::ranges::find_if(s.blocks, [&](const Block& b) { return b.wall == k; });
    };
    if (!s.autoC0.empty()) {
        double g = 0;
        for (std::size_t d = 0; d < dim; ++d)
            g += s.gravity[d] * s.gravity[d];
        g = std::sqrt(g);
        double top = -kInf, bottom = kInf, vmax = 0;
        for (const Block& b : s.blocks) {
            if (b.wall != BoundaryKind::None) continue;
            for (int c = 0; c < (1 << dim); ++c) { // the block's corners along -g
                double up = 0;
                for (std::size_t d = 0; d < dim; ++d)
                    up -= (g > 0 ? s.gravity[d] / g : 0) * ((c >> d) & 1 ? b.hi[d] : b.lo[d]);
                top = std::max(top, up), bottom = std::min(bottom, up);
            }
            double v2 = 0;
            for (double v : b.velocity)
                v2 += v * v;
            vmax = std::max(vmax, std::sqrt(v2) + (b.perturbation ? std::abs(b.perturbation->amplitude) : 0) +
                                      (b.velocityField ? std::abs(b.velocityField->amplitude) : 0));
        }
        const double height = top > bottom ? top - bottom : 0;
        const double speed = std::max(std::sqrt(2 * g * height), vmax);
        for (std::size_t k : s.autoC0) {
            if (!(speed > 0))
                throw InvalidArgument(
                    joinIndex("passes", k) +
                    ".c0 = \"auto\": no speed to scale it from: the fluid has "
                    "no height under gravity (a momentum body_force) and no initial velocity; give c0 "
                    "as a number (10 x the largest speed you expect)");
            std::get<EquationOfState>(s.passes[k]).c0 = 10 * speed;
        }
        if (s.firstEos && std::isnan(s.firstEos->c0)) s.firstEos->c0 = 10 * speed;
    }
    for (std::size_t k = 0; k < s.passes.size(); ++k) {
        const std::string path = joinIndex("passes", k);
        if (auto* w = std::get_if<WallPressure>(&s.passes[k])) {
            const auto edac =
                std::ranges::find_if(s.passes, [](const Pass& q) { return std::holds_alternative<Edac>(q); });
            if (edac != s.passes.end() && !s.firstEos) {
                // EDAC evolves the fluid's pressure; the wall's density is that of the linear law EDAC's pressure
                // stands for, rho_w = rho0 (1 + p_w / (rho0 c0^2)) (Ramachandran & Puri 2019, Adami et al. 2012 with
                // gamma = 1), rho0 the fluid's density at rest.
                const auto fluid =
                    std::ranges::find_if(s.blocks, [](const Block& b) { return b.wall == BoundaryKind::None; });
                w->eos = EquationOfState{EosType::Tait, 1.0, fluid != s.blocks.end() ? fluid->density : 1.0,
                                         std::get<Edac>(*edac).c0};
            } else if (!s.firstEos || s.firstEos->type != EosType::Tait) {
                throw InvalidArgument(path + " (wall_pressure): the wall density inverts the Tait equation of state; "
                                             "put an equation_of_state pass with eos = \"tait\" before it (or an "
                                             "edac pass, whose c0 it then uses with gamma = 1)");
            } else {
                w->eos = *s.firstEos;
            }
            w->gravity = s.gravity;
            if (!has(BoundaryKind::Dummy))
                throw InvalidArgument(path + " (wall_pressure): no particle block has boundary = \"dummy\" (or is a "
                                             "container): the pass has no wall particles to set");
        }
        if (auto* tv = std::get_if<TransportVelocity>(&s.passes[k]); tv && std::isnan(tv->backgroundPressure)) {
            if (!s.firstEos || s.firstEos->type != EosType::Tait)
                throw InvalidArgument(path + ".background_pressure = \"auto\": it is rho0 c0^2 of a Tait equation of "
                                             "state, and the scene has none; give the pressure as a number");
            tv->backgroundPressure = s.firstEos->rho0 * s.firstEos->c0 * s.firstEos->c0;
        }
        if (auto* dd = std::get_if<DensityDiffusion>(&s.passes[k])) {
            if (!s.firstEos || s.firstEos->type != EosType::Tait)
                throw InvalidArgument(path + " (density_diffusion): it scales with the Tait c0 (and the fourtakas form "
                                             "uses its rho0 and gamma); put an equation_of_state pass with eos = "
                                             "\"tait\" among the passes");
            dd->c0 = s.firstEos->c0, dd->rho0 = s.firstEos->rho0, dd->gamma = s.firstEos->gamma;
            dd->gravity = s.gravity;
            const bool continuity =
                std::ranges::any_of(s.passes.begin(), s.passes.begin() + static_cast<std::ptrdiff_t>(k),
                                    [](const Pass& q) { return std::holds_alternative<ContinuityDensity>(q); });
            if (!continuity)
                throw InvalidArgument(path + " (density_diffusion): it adds to the continuity equation's density_rate; "
                                             "put a continuity_density pass before it");
        }
        if (auto* rw = std::get_if<RepulsiveWall>(&s.passes[k])) {
            if (!has(BoundaryKind::Repulsive))
                throw InvalidArgument(path + " (repulsive_wall): no particle block has boundary = \"repulsive\": the "
                                             "pass has no wall points");
            if (!(rw->range > 0)) rw->range = firstBlock(BoundaryKind::Repulsive).spacing;
            if (!(rw->range > 0))
                throw InvalidArgument(path + ".range: the repulsive wall block is not a lattice; give range (r0)");
        }
    }
    // Order: the wall pressure between the equation of state and the momentum pass; the repulsive force after the
    // momentum pass (which resets the acceleration it adds to).
    auto indexOf = [&](auto pred) {
        for (std::size_t k = 0; k < s.passes.size(); ++k)
            if (pred(s.passes[k])) return static_cast<std::ptrdiff_t>(k);
        return std::ptrdiff_t{-1};
    };
    const auto isMomentum = [](const Pass& q) {
        return std::holds_alternative<Momentum>(q) || std::holds_alternative<StressMomentum>(q);
    };
    const std::ptrdiff_t eos = indexOf([](const Pass& q) { return std::holds_alternative<EquationOfState>(q); });
    const std::ptrdiff_t momentum = indexOf(isMomentum);
    const std::ptrdiff_t wall = indexOf([](const Pass& q) { return std::holds_alternative<WallPressure>(q); });
    const std::ptrdiff_t repulsive = indexOf([](const Pass& q) { return std::holds_alternative<RepulsiveWall>(q); });
    if (wall >= 0 && (wall < eos || (momentum >= 0 && wall > momentum)))
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(wall)) +
                              " (wall_pressure): it overwrites the walls' pressure from the fluid's, so it must come "
                              "after the equation_of_state pass and before the momentum pass");
    const std::ptrdiff_t edac = indexOf([](const Pass& q) { return std::holds_alternative<Edac>(q); });
    if (edac >= 0 && eos >= 0)
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(edac)) +
                              " (edac): it evolves the pressure itself, and " +
                              joinIndex("passes", static_cast<std::size_t>(eos)) +
                              " (equation_of_state) would overwrite it; use one of the two");
    if (edac >= 0 && momentum >= 0 && edac > momentum)
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(edac)) +
                              " (edac): the momentum pass reads its pressure and sound speed; put edac before it");
    const std::ptrdiff_t transport =
        indexOf([](const Pass& q) { return std::holds_alternative<TransportVelocity>(q); });
    if (transport >= 0 && (momentum < 0 || transport < momentum))
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(transport)) +
                              " (transport_velocity): its extra stress adds to the acceleration that a momentum pass "
                              "computes; put it after the momentum pass");
    if (repulsive >= 0 && (momentum < 0 || repulsive < momentum))
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(repulsive)) +
                              " (repulsive_wall): it adds to the acceleration that a momentum pass computes; put it "
                              "after the momentum pass");
    // The Eulerian frame: the pass adds the convective terms to every rate, so it comes last, and the density of the
    // fixed nodes has to be integrated (a kernel sum over particles that do not move never changes).
    const std::ptrdiff_t eulerian = indexOf([](const Pass& q) { return std::holds_alternative<EulerianAdvection>(q); });
    if (eulerian >= 0) {
        const std::string at = joinIndex("passes", static_cast<std::size_t>(eulerian)) + " (eulerian)";
        if (eulerian + 1 != static_cast<std::ptrdiff_t>(s.passes.size()))
            throw InvalidArgument(at +
                                  ": it adds the convective terms to the rates every other pass computes; make "
                                  "it the last pass (" +
                                  joinIndex("passes", s.passes.size() - 1) + " is '" +
                                  std::string(passName(s.passes.back())) + "')");
        if (indexOf([](const Pass& q) { return std::holds_alternative<ContinuityDensity>(q); }) < 0)
            throw InvalidArgument(at + ": the particles stay fixed, so their density must be integrated; add a "
                                       "continuity_density pass (and no summation_density, normalised_density or "
                                       "reconstructed_density)");
        const std::ptrdiff_t summed = indexOf([](const Pass& q) {
            return std::holds_alternative<SummationDensity>(q) || std::holds_alternative<NormalisedDensity>(q) ||
                   std::holds_alternative<ReconstructedDensity>(q) || std::holds_alternative<GradhDensity>(q);
        });
        if (summed >= 0)
            throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(summed)) + " (" +
                                  std::string(passName(s.passes[static_cast<std::size_t>(summed)])) + "): with the " +
                                  "eulerian pass the particles stay fixed and a kernel sum would hold the density "
                                  "constant; use continuity_density alone");
    }
    auto needPass = [&](BoundaryKind k, std::string_view pass, const char* what) {
        if (!has(k)) return;
        const bool found = std::ranges::any_of(s.passes, [&](const Pass& q) { return passName(q) == pass; });
        if (!found)
            throw InvalidArgument(firstBlock(k).path + ".boundary = \"" +
                                  std::string(kBoundaryKinds[static_cast<int>(k)]) + "\": " + what +
                                  "; add a pass with type = \"" + std::string(pass) + "\"");
    };
    needPass(BoundaryKind::Dummy, "wall_pressure",
             "dummy wall particles take their pressure from the wall_pressure pass");
    needPass(BoundaryKind::Repulsive, "repulsive_wall", "repulsive wall points act through the repulsive_wall pass");
    if (has(BoundaryKind::Mirror) && has(BoundaryKind::Dummy))
        throw InvalidArgument(
            firstBlock(BoundaryKind::Mirror).path +
            ".boundary = \"mirror\": the wall_pressure pass of the dummy walls sets every particle "
            "past the fluid, where the mirror ghosts sit, so mirror and dummy walls cannot be mixed in "
            "one scene; make every container \"mirror\" (and drop wall_pressure) or every one \"dummy\"");
    if (has(BoundaryKind::Dummy) && has(BoundaryKind::Dynamic))
        throw InvalidArgument(firstBlock(BoundaryKind::Dynamic).path +
                              ".boundary = \"dynamic\": the wall_pressure pass sets every fixed boundary particle, so "
                              "dynamic and dummy walls cannot be mixed in one scene; make this block \"dummy\" too");
}

} // namespace sph::scene_detail
