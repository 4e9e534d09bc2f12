#pragma once
/// @file
/// @brief The fields a Simulation's store will hold, from the initial fields and the passes alone (no particle): the
/// constructor's rules (engine/simulation.cpp) as a function, so that an estimate can size the store before it
/// exists. tests/scenes/scene_estimate_test.cpp checks it against Simulation::liveFields() on every shipped scene.
#include <string>
#include <vector>

#include "core/fields.hpp"
#include "physics/pass.hpp"

namespace sph {

struct LiveField {
    std::string name;
    FieldKind kind;
};

/// @brief `initial` (the fields the particles arrive with, in their order), then velocity, the elastic stress, the
/// Cullen & Dehnen switch's acceleration and every field a pass declares, in the pipeline's order, each once.
std::vector<LiveField> liveFieldsOf(const std::vector<LiveField>& initial, const std::vector<Pass>& passes);

/// @brief Values per particle of these fields in `dim` dimensions (a vector has dim, a tensor dim^2).
int componentsOf(const std::vector<LiveField>& fields, int dim);

} // namespace sph
