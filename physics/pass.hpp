#pragma once
/// @file
/// @brief The closed set of passes a scene composes (a std::variant, chosen once per run: no virtual calls).
#include <array>
#include <cstddef>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "physics/common/density.hpp"
#include "physics/common/energy.hpp"
#include "physics/common/equation_of_state.hpp"
#include "physics/common/momentum.hpp"
#include "physics/common/smoothing_length.hpp"
#include "physics/common/strain_rate.hpp"
#include "physics/corrections/gradient_correction.hpp"
#include "physics/corrections/reconstructed_density.hpp"
#include "physics/corrections/xsph.hpp"
#include "physics/gas/gas_force.hpp"
#include "physics/gas/godunov_force.hpp"
#include "physics/gas/gradh_density.hpp"
#include "physics/gas/viscosity_switch.hpp"
#include "physics/solids/elastic_stress.hpp"
#include "physics/solids/stress_momentum.hpp"
#include "physics/walls/repulsive_wall.hpp"
#include "physics/walls/wall_pressure.hpp"
#include "physics/water/density_diffusion.hpp"
#include "physics/water/edac.hpp"
#include "physics/water/eulerian.hpp"
#include "physics/water/particle_shifting.hpp"
#include "physics/water/smoothed_pressure.hpp"
#include "physics/water/transport_velocity.hpp"

namespace sph {

using Pass =
    std::variant<SummationDensity, NormalisedDensity, ContinuityDensity, ReconstructedDensity, EquationOfState,
                 GradientCorrection, StrainRate, Momentum, Energy, SmoothingLengthUpdate, ElasticStress, StressMomentum,
                 Xsph, ParticleShifting, GradhDensity, GasForce, ViscositySwitch, WallPressure, DensityDiffusion,
                 RepulsiveWall, SmoothedPressure, TransportVelocity, Edac, GodunovForce, EulerianAdvection>;

inline std::string_view passName(const Pass& pass) {
    return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::name; }, pass);
}

/// The names of Pass's alternatives in the variant's order: the pass types a scene may name (`type = "..."`).
inline constexpr auto kPassNames = []<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<std::string_view, sizeof...(I)>{std::variant_alternative_t<I, Pass>::name...};
}
(std::make_index_sequence<std::variant_size_v<Pass>>{});

static_assert(
    [] {
        for (std::size_t i = 0; i < kPassNames.size(); ++i)
            for (std::size_t j = i + 1; j < kPassNames.size(); ++j)
                if (kPassNames[i] == kPassNames[j]) return false;
        return true;
    }(),
    "two alternatives of sph::Pass share a name");

/// Calls f(std::type_identity<P>{}) for the alternative P of Pass whose name is `name`; false when there is none.
template <class F>
bool visitPassType(std::string_view name, F&& f) {
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
        return ((std::variant_alternative_t<I, Pass>::name == name &&
                 (static_cast<void>(f(std::type_identity<std::variant_alternative_t<I, Pass>>{})), true)) ||
                ...);
    }
    (std::make_index_sequence<std::variant_size_v<Pass>>{});
}

} // namespace sph
