/// @file
/// @brief The scene binding of transport_velocity (physics/scene_binding.hpp): background_pressure = "auto" from the
/// Tait law, and its place after the momentum pass.
#include "physics/water/transport_velocity.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys TransportVelocity::sceneKeys(const PassTable&) {
    return {"type", "background_pressure"};
}

TransportVelocity TransportVelocity::fromScene(const Reader& r, Spec&) { // "auto": completeScene
    TransportVelocity p;
    if (const toml::node* pb = r.find("background_pressure"); !pb || pb->as_string()) {
        if (pb)
            r.check("background_pressure", pb->as_string()->get() == "auto",
                    "must be a number > 0 or \"auto\" (rho0 c0^2 of the Tait equation of state)");
        p.backgroundPressure = std::numeric_limits<double>::quiet_NaN();
    } else {
        p.backgroundPressure = r.number("background_pressure", 0.0);
        positive(r, "background_pressure", p.backgroundPressure);
    }
    return p;
}

void TransportVelocity::completeScene(Spec& s, std::size_t index) {
    const std::string path = joinIndex("passes", index);
    if (std::isnan(backgroundPressure)) {
        const EquationOfState* eos = EquationOfState::firstInScene(s);
        if (!eos || eos->type != EosType::Tait)
            throw InvalidArgument(path + ".background_pressure = \"auto\": it is rho0 c0^2 of a Tait equation of "
                                         "state, and the scene has none; give the pressure as a number");
        backgroundPressure = eos->rho0 * eos->c0 * eos->c0;
    }
    // The first one's order: after the momentum pass, whose acceleration its extra stress adds to.
    const auto k = static_cast<std::ptrdiff_t>(index);
    const std::ptrdiff_t momentum = momentumIndex(s);
    if (indexOf<TransportVelocity>(s.passes) == k && (momentum < 0 || k < momentum))
        throw InvalidArgument(path + " (transport_velocity): its extra stress adds to the acceleration that a momentum "
                                     "pass computes; put it after the momentum pass");
}

// background_pressure = "auto" is written as the number it resolved to (completeScene); extraStress is no key.
void TransportVelocity::toScene(const TransportVelocity& p, PassWriter& w) {
    w.number("background_pressure", p.backgroundPressure);
}

} // namespace sph
