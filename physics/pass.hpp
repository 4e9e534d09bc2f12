#pragma once
/// @file
/// @brief The closed set of passes a scene composes (a std::variant, chosen once per run: no virtual calls).
#include <variant>

#include "physics/density.hpp"
#include "physics/density_diffusion.hpp"
#include "physics/edac.hpp"
#include "physics/elastic_stress.hpp"
#include "physics/energy.hpp"
#include "physics/eulerian.hpp"
#include "physics/equation_of_state.hpp"
#include "physics/gas_force.hpp"
#include "physics/godunov_force.hpp"
#include "physics/gradh_density.hpp"
#include "physics/gradient_correction.hpp"
#include "physics/momentum.hpp"
#include "physics/particle_shifting.hpp"
#include "physics/reconstructed_density.hpp"
#include "physics/repulsive_wall.hpp"
#include "physics/smoothed_pressure.hpp"
#include "physics/smoothing_length.hpp"
#include "physics/strain_rate.hpp"
#include "physics/transport_velocity.hpp"
#include "physics/stress_momentum.hpp"
#include "physics/viscosity_switch.hpp"
#include "physics/wall_pressure.hpp"
#include "physics/xsph.hpp"

namespace sph {

using Pass = std::variant<SummationDensity, NormalisedDensity, ContinuityDensity, ReconstructedDensity,
                          EquationOfState, GradientCorrection, StrainRate, Momentum, Energy, SmoothingLengthUpdate,
                          ElasticStress, StressMomentum, Xsph, ParticleShifting, GradhDensity, GasForce,
                          ViscositySwitch, WallPressure, DensityDiffusion, RepulsiveWall, SmoothedPressure,
                          TransportVelocity, Edac, GodunovForce, EulerianAdvection>;

inline std::string_view passName(const Pass& pass) {
    return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::name; }, pass);
}

} // namespace sph
