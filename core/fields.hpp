#pragma once
/// @file
/// @brief Names and shapes of the fields a particle store can hold. A pass names the fields it reads and writes
/// with these; the store allocates only the union.
#include <string_view>

namespace sph {

/// @brief Shape of a field: one value, Dim components, or a Dim x Dim tensor (row-major components).
enum class FieldKind { Scalar, Vector, Tensor };

/// @brief Number of Real components a field of this kind has in Dim dimensions.
constexpr int componentCount(FieldKind kind, int dim) {
    return kind == FieldKind::Scalar ? 1 : kind == FieldKind::Vector ? dim : dim * dim;
}

/// @brief The field names used across the engine (HDF5 datasets carry the same names).
namespace field {
inline constexpr std::string_view position = "position";                           ///< x, vector (always present)
inline constexpr std::string_view velocity = "velocity";                           ///< v, vector
inline constexpr std::string_view acceleration = "acceleration";                   ///< dv/dt, vector
inline constexpr std::string_view mass = "mass";                                   ///< m, scalar
inline constexpr std::string_view density = "density";                             ///< rho, scalar
inline constexpr std::string_view density_rate = "density_rate";                   ///< drho/dt, scalar
inline constexpr std::string_view pressure = "pressure";                           ///< p, scalar
inline constexpr std::string_view sound_speed = "sound_speed";                     ///< c, scalar
inline constexpr std::string_view internal_energy = "internal_energy";             ///< e, scalar
inline constexpr std::string_view internal_energy_rate = "internal_energy_rate";   ///< de/dt, scalar
inline constexpr std::string_view smoothing_length = "smoothing_length";           ///< h, scalar
inline constexpr std::string_view smoothing_length_rate = "smoothing_length_rate"; ///< dh/dt, scalar
inline constexpr std::string_view strain_rate = "strain_rate";                     ///< epsilon^{ab}, tensor
inline constexpr std::string_view shepard = "shepard";                             ///< sum_j (m_j/rho_j) W_ij, scalar
inline constexpr std::string_view gradient_correction = "gradient_correction"; ///< L_i, tensor (corrected gradients)
inline constexpr std::string_view deviatoric_stress = "deviatoric_stress";     ///< S^{ab}, tensor (elastic solid)
inline constexpr std::string_view deviatoric_stress_rate = "deviatoric_stress_rate"; ///< dS^{ab}/dt, tensor
inline constexpr std::string_view xsph_correction = "xsph_correction";               ///< XSPH drift correction, vector
inline constexpr std::string_view viscous_velocity =
    "viscous_velocity"; ///< velocity in the viscous term (walls: ghost), vector
inline constexpr std::string_view shifting_velocity = "shifting_velocity"; ///< particle-shifting drift, vector
} // namespace field

} // namespace sph
