#pragma once
/// @file
/// @brief Equations of state, a per-particle pass writing pressure and sound speed from density (and energy):
/// - ideal gas:  p = (gamma - 1) rho e,            c = sqrt(gamma (gamma - 1) e)          (Liu & Liu eq. 4.49)
/// - Tait (weakly compressible): p = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma,
///               c = c0 (rho/rho0)^((gamma-1)/2)                                         (Monaghan 1994)
/// - isothermal: p = c0^2 rho,                     c = c0
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

enum class EosType { IdealGas, Tait, Isothermal };

struct EquationOfState {
    static constexpr std::string_view name = "equation_of_state";
    static constexpr bool readsNeighbours = false; ///< a function of each particle's own state
    EosType type = EosType::IdealGas;
    double gamma = 1.4; ///< adiabatic index (ideal gas) or Tait exponent (often 7)
    double rho0 = 1.0;  ///< reference density (Tait)
    double c0 = 1.0;    ///< reference sound speed (Tait, isothermal)

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in equation_of_state_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static EquationOfState fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const EquationOfState&, scene_detail::PassWriter&);
    bool operator==(const EquationOfState&) const = default;
    void completeScene(scene_detail::Spec&, std::size_t index);
    /// The eos key chooses the others: checked before them (a string, one of the laws).
    static void checkSceneChoice(const scene_detail::PassTable&);
    /// `eos = "..."`, for the message about an unknown key.
    static std::string sceneChoice(const scene_detail::PassTable&);
    /// The scene's first equation_of_state pass, its c0 = "auto" resolved (nullptr: none); for the passes that take
    /// their equation of state from it.
    static const EquationOfState* firstInScene(scene_detail::Spec&);
    /// @throws InvalidArgument for a parameter outside its range (gamma > 1 for the ideal gas, ...)
    void validate() const;
    /// c0 of the Tait and isothermal laws; 0 for the ideal gas (its sound speed follows the energy).
    double soundSpeedAtRest() const { return type == EosType::IdealGas ? 0 : c0; }
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
