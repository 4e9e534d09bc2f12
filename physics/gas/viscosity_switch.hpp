#pragma once
/// @file
/// @brief A time-dependent artificial viscosity: each particle carries its own alpha_i (field viscosity_alpha),
/// integrated with the other rates. Two forms:
///
/// Morris & Monaghan (1997), with the source of Rosswog et al. (2000):
///   dalpha_i/dt = -(alpha_i - alpha_min) / tau_i + f_i max(-div v_i, 0) (alpha_max - alpha_i),
///   tau_i = h_i / (decay c_i)   (decay = 0.1: alpha falls back to alpha_min within about 10 h / c behind a shock),
/// and f_i the Balsara (1995) limiter |div v| / (|div v| + |curl v| + 1e-4 c_i / h_i) when `balsara` is on (it turns
/// the switch off in shear flows; in 1-D, where curl v = 0, it is 1). div v and curl v come from gradh_density.
///
/// Cullen & Dehnen (2010, MNRAS 408, 669), which reacts to a shock before it arrives: the indicator is the rate at
/// which the flow starts to converge, A_i = xi_i max(-d(div v)_i/dt, 0), with
///   d(div v)/dt = div a - tr(V V)     (V_ab = d v_a / d x_b; the Lagrangian derivative of div v, their eq. 9),
/// V and grad a from the SPH gradient -1/(Omega_i rho_i) sum_j m_j (q_i - q_j) (x) grad_i W_ij(h_i), a being the
/// previous evaluation's acceleration (as in Phantom, Price et al. 2018), and the limiter of their eq. 18
///   xi_i = |2 (1 - R_i)^4 div v_i|^2 / (|2 (1 - R_i)^4 div v_i|^2 + tr(S_i S_i^T)),
///   R_i = 1/rho_i sum_j sign(div v_j) m_j W_ij(h_i)   (self term included; -1 deep in a convergent flow),
/// S_i the traceless symmetric part of V (shear; xi = 1 without shear, so in 1-D). With H_i = kappa h_i (their h is
/// the support radius) and v_sig,i = max_j [(c_i + c_j)/2 - min(0, v_ij . rhat_ij)] over the neighbours in H_i:
///   alpha_loc,i = max(alpha_min, alpha_max H_i^2 A_i / (v_sig,i^2 + H_i^2 A_i))        (their eq. 13),
/// and alpha_i decays to alpha_loc,i over tau_i = H_i / (2 decay v_sig,i) (their eq. 14 with l = decay; they take
/// 0.05, Phantom's equivalent is 0.1, the default here; at rest with the cubic spline it is M&M's 10 h / c). Their
/// instant rise (alpha_i = alpha_loc,i where alpha_loc,i > alpha_i): alpha_loc,i is written to the field
/// viscosity_alpha_local, and gas_force uses max(alpha_i, alpha_loc,i); the integrated alpha_i (an integrator
/// restores its values within a step, so a pass cannot set it) follows it up over h_i / v_sig,i,
/// dalpha_i/dt = (alpha_loc,i - alpha_i) v_sig,i / h_i, and then decays from there.
///
/// Alpha starts at alpha_max (the first evaluation sets every alpha that is still 0): a discontinuity in the
/// initial state is treated as a shock until the flow shows otherwise. The gas_force pass reads alpha_i with
/// alpha_from_switch = true.
#include <string>
#include <vector>

#include "physics/gas/gas_force.hpp"
#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

namespace field { // the field names this pass brings (core/fields.hpp has the shared ones)
inline constexpr std::string_view viscosity_alpha_rate = "viscosity_alpha_rate";
} // namespace field

enum class SwitchForm { MorrisMonaghan, CullenDehnen };

struct ViscositySwitch {
    static constexpr std::string_view name = "viscosity_switch";
    double alphaMin = 0.1; ///< >= 0
    double alphaMax = 1.0; ///< > alpha_min
    double decay = 0.1;    ///< M&M's C (tau = h / (C c)) or C&D's l (tau = kappa h / (2 l v_sig)), > 0
    bool balsara = true;   ///< Balsara limiter on the source (Morris & Monaghan form)
    SwitchForm form = SwitchForm::MorrisMonaghan;

    /// @throws InvalidArgument for a parameter outside its range
    void validate() const;
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in viscosity_switch_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static ViscositySwitch fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const ViscositySwitch&, scene_detail::PassWriter&);
    bool operator==(const ViscositySwitch&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
