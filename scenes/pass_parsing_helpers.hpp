#pragma once
/// @file
/// @brief What the passes' scene bindings (physics/scene_binding.hpp) share: the artificial_viscosity sub-table, the
/// terms the momentum and energy passes read alike, and the lookups of the rules between passes and blocks (the
/// first pass of a type, the momentum pass, the wall blocks, the flow speed the scene expects).
#include <cstddef>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "physics/common/artificial_viscosity.hpp"
#include "physics/common/momentum.hpp"
#include "physics/pass.hpp"
#include "scenes/pass_writer.hpp"
#include "scenes/scene_reader.hpp"
#include "scenes/scene_spec.hpp"

namespace sph::scene_detail {

/// The artificial_viscosity = { alpha, beta, eta } sub-table of a pass (nullopt when absent).
std::optional<ArtificialViscosity> parseViscosity(const Reader& pass);
/// Its inverse: the sub-table when there is a viscosity, nothing when there is none.
void writeViscosity(PassWriter& pass, const std::optional<ArtificialViscosity>& av);

/// The values of the force terms' choices, in PressureForm's and ViscousForm's order.
inline constexpr std::string_view kPressureForms[] = {"symmetric", "average"};
inline constexpr std::string_view kViscousForms[] = {"strain_rate", "morris"};

/// The terms the momentum and energy passes share, read in this order (the first bad key is the one reported).
struct ForceTerms {
    PressureForm form;
    std::optional<ArtificialViscosity> artificialViscosity;
    double viscosity;
    ViscousForm viscousForm;
    double viscousEta;
    bool correctedGradient;

    /// Their keys, in the order of the format reference (the pass adds its own after them).
    static SceneKeys keys();
    explicit ForceTerms(const Reader& r);
    template <class P>
    void apply(P& p) const {
        p.form = form;
        p.artificialViscosity = artificialViscosity;
        p.viscosity = viscosity;
        p.viscousForm = viscousForm;
        p.viscousEta = viscousEta;
        p.correctedGradient = correctedGradient;
    }
    /// The inverse of the parse: the terms of a momentum or energy pass as their keys. viscous_eta only with
    /// viscous_form = "morris" (the parse refuses it with the other form, and then keeps its default).
    template <class P>
    static void write(const P& p, PassWriter& w) {
        w.string("form", kPressureForms[p.form == PressureForm::Symmetric ? 0 : 1]);
        writeViscosity(w, p.artificialViscosity);
        w.number("viscosity", p.viscosity);
        w.string("viscous_form", kViscousForms[p.viscousForm == ViscousForm::StrainRate ? 0 : 1]);
        if (p.viscousForm == ViscousForm::Morris) w.number("viscous_eta", p.viscousEta);
        w.boolean("corrected_gradient", p.correctedGradient);
    }
};

/// The index of the first pass of type P, -1 when there is none.
template <class P>
std::ptrdiff_t indexOf(const std::vector<Pass>& passes) {
    for (std::size_t k = 0; k < passes.size(); ++k)
        if (std::holds_alternative<P>(passes[k])) return static_cast<std::ptrdiff_t>(k);
    return -1;
}

/// The index of the momentum pass of the order rules (the first pass declaring `sceneMomentum`), -1 when none.
std::ptrdiff_t momentumIndex(const Spec& s);

/// Whether a particle block has boundary = k.
bool hasBoundary(const Spec& s, BoundaryKind k);
/// The first particle block with boundary = k (there must be one: hasBoundary).
const Block& firstBlock(const Spec& s, BoundaryKind k);
/// The boundary kind called `name` (one of kBoundaryKinds).
BoundaryKind boundaryKind(std::string_view name);

/// The largest speed the scene expects of its fluid: sqrt(2 g H) of the fluid blocks' height H under gravity (the
/// first momentum pass's body_force), or the fastest initial velocity (with perturbations) if larger; 0 for none.
double expectedSpeed(const Spec& s);

} // namespace sph::scene_detail
