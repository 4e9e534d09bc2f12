#pragma once
/// @file
/// @brief Grad-h density (Springel & Hernquist 2002, MNRAS 333, 649; Price 2012, J. Comput. Phys. 231, 759): the
/// smoothing length and the density of each particle solved together, by Newton-Raphson on
///   f(h_i) = rho_i(h_i) - m_i (eta / h_i)^d = 0,   rho_i(h) = sum_j m_j W(r_ij, h)   (self term included),
/// i.e. rho_i h_i^d = eta^d m_i (eta ~ 1.2 for the cubic spline: about 2 kappa eta neighbours in 1-D). It writes
/// - density and smoothing_length;
/// - gradh_omega  Omega_i = 1 - (dh_i/drho_i) sum_j m_j dW_ij(h_i)/dh_i = 1 + h_i/(d rho_i) sum_j m_j dW_ij/dh,
///   the factor of the grad-h momentum and energy equations (gas_force.hpp);
/// - velocity_divergence  (div v)_i = -1/(Omega_i rho_i) sum_j m_j v_ij . grad_i W_ij(h_i)   (Price 2012),
///   and in 2-D and 3-D velocity_curl |curl v|_i, the inputs of the viscosity switch (viscosity_switch.hpp).
///
/// The neighbour list is built over searchScale x the support of the h it starts from, so h may grow by that
/// factor within one evaluation; a particle whose solution lies beyond stops there and goes on growing in the next
/// evaluation (with the CFL step h changes by much less than that per step).
#include <cstdint>
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

/// The gas passes' pair loops run on one thread below this many particles: a parallel region costs a few
/// microseconds (far more on an oversubscribed machine), comparable to the whole loop over a 1-D tube.
inline constexpr std::int64_t kGasParallelFrom = 4096;

namespace field { // the field names this pass brings (core/fields.hpp has the shared ones)
inline constexpr std::string_view gradh_omega = "gradh_omega";
inline constexpr std::string_view velocity_divergence = "velocity_divergence";
inline constexpr std::string_view velocity_curl = "velocity_curl";
} // namespace field

struct GradhDensity {
    static constexpr std::string_view name = "gradh_density";
    /// The neighbour search covers this multiple of kappa h (Simulation reads it): the room h has to grow.
    static constexpr double searchScale = 1.25;
    double eta = 1.2;        ///< h = eta (m / rho)^(1/d), > 0
    double tolerance = 1e-6; ///< converged when |h_new - h| < tolerance h, in (0, 0.1)
    int maxIterations = 30;  ///< Newton-Raphson iterations before giving up (throws InvalidState), >= 1

    /// @throws InvalidArgument for a parameter outside its range
    void validate() const;
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in gradh_density_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static GradhDensity fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const GradhDensity&, scene_detail::PassWriter&);
    bool operator==(const GradhDensity&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
