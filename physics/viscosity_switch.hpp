#pragma once
/// @file
/// @brief A time-dependent artificial viscosity: each particle carries its own alpha_i (field viscosity_alpha),
/// integrated with the other rates (Morris & Monaghan 1997, with the source of Rosswog et al. 2000):
///   dalpha_i/dt = -(alpha_i - alpha_min) / tau_i + f_i max(-div v_i, 0) (alpha_max - alpha_i),
///   tau_i = h_i / (decay c_i)   (decay = 0.1: alpha falls back to alpha_min within about 10 h / c behind a shock),
/// and f_i the Balsara (1995) limiter |div v| / (|div v| + |curl v| + 1e-4 c_i / h_i) when `balsara` is on (it turns
/// the switch off in shear flows; in 1-D, where curl v = 0, it is 1). div v and curl v come from gradh_density.
/// Alpha starts at alpha_max (the first evaluation sets every alpha that is still 0): a discontinuity in the
/// initial state is treated as a shock until the flow shows otherwise. The gas_force pass reads alpha_i with
/// alpha_from_switch = true.
#include <vector>

#include "physics/gas_force.hpp"
#include "physics/pass_context.hpp"

namespace sph {

inline constexpr std::string_view kViscosityAlphaRate = "viscosity_alpha_rate";

struct ViscositySwitch {
    static constexpr std::string_view name = "viscosity_switch";
    double alphaMin = 0.1; ///< >= 0
    double alphaMax = 1.0; ///< > alpha_min
    double decay = 0.1;    ///< the decay constant (Morris & Monaghan's C), tau = h / (decay c), > 0
    bool balsara = true;   ///< Balsara limiter on the source

    /// @throws InvalidArgument for a parameter outside its range
    void validate() const;
    std::vector<FieldUse> fields() const;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
