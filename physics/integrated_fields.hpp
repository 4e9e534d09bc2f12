#pragma once
/// @file
/// @brief What the integrator advances for a pipeline, derived from the passes' own declarations: every written rate
/// (FieldUse::rateOf, physics/pass_context.hpp) advances its field, unless another pass sets that field outright for
/// the moving particles (summation density makes continuity's density rate moot); a pass that keeps the particles
/// fixed (`static constexpr bool keepsParticlesFixed`, the Eulerian pass) stops the positions from being advanced.
#include <string>
#include <string_view>
#include <vector>

#include "physics/pass.hpp"

namespace sph {

/// @brief One value/rate pair the integrator advances (value' = rate), component by component.
struct IntegratedField {
    std::string_view value;
    std::string_view rate;
    FieldKind kind;
};

/// @brief The integrand of a pipeline, by field name (Simulation::integrand binds it to the store's arrays).
struct IntegratedFields {
    bool positions = true;               ///< position' = velocity (+ drift, + dt/2 kick); false for fixed particles
    std::string_view drift;              ///< RateRole::Drift field added to the velocity, "" for none
    std::string_view kick;               ///< RateRole::Kick field, "" for none
    std::vector<IntegratedField> others; ///< in the order the passes declare them
};

/// @throws InvalidArgument naming the passes: two passes that each declare a drift of the positions, or a drift or
/// kick declared beside a pass that keeps the particles fixed
IntegratedFields integratedFields(const std::vector<Pass>& passes);

} // namespace sph
