/// @file
/// @brief The integrand from the passes' declarations (physics/integrated_fields.hpp).
#include "physics/integrated_fields.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace sph {

IntegratedFields integratedFields(const std::vector<Pass>& passes) {
    struct Declared {
        FieldUse use;
        std::size_t pass;
    };
    std::vector<Declared> rates;
    std::vector<Declared> setters; // fields written outright for the moving particles
    std::string fixedBy;           // the pass that keeps the particles fixed, if any
    for (std::size_t k = 0; k < passes.size(); ++k)
        std::visit(
            [&](const auto& pass) {
                using P = std::decay_t<decltype(pass)>;
                if constexpr (requires { P::keepsParticlesFixed; })
                    if (P::keepsParticlesFixed) fixedBy = std::string(P::name);
                for (const FieldUse& u : pass.fields()) {
                    if (!u.written) continue;
                    if (!u.rateOf.empty())
                        rates.push_back({u, k});
                    else if (!u.boundaryOnly)
                        setters.push_back({u, k});
                }
            },
            passes[k]);

    auto name = [&](std::size_t k) { return "'" + std::string(passName(passes[k])) + "'"; };
    IntegratedFields out;
    out.positions = fixedBy.empty();
    std::size_t driftPass = 0;
    for (const Declared& r : rates) {
        if (r.use.role != RateRole::Rate) {
            if (!fixedBy.empty())
                throw InvalidArgument(
                    "the " + fixedBy + " pass keeps the particles fixed, and the field '" + std::string(r.use.name) +
                    "' (pass " + name(r.pass) +
                    ") would move them; drop that pass (the fixed arrangement needs no regularising)");
            std::string_view& slot = r.use.role == RateRole::Drift ? out.drift : out.kick;
            if (!slot.empty() && slot != r.use.name)
                throw InvalidArgument("the passes " + name(driftPass) + " and " + name(r.pass) + " both correct the " +
                                      (r.use.role == RateRole::Drift ? "drift velocity" : "drift acceleration") +
                                      " ('" + std::string(slot) + "', '" + std::string(r.use.name) + "'); use one");
            slot = r.use.name;
            driftPass = r.pass;
            continue;
        }
        const bool known =
            std::ranges::any_of(out.others, [&](const IntegratedField& f) { return f.rate == r.use.name; });
        const bool setElsewhere = std::ranges::any_of(
            setters, [&](const Declared& s) { return s.use.name == r.use.rateOf && s.pass != r.pass; });
        if (!known && !setElsewhere) out.others.push_back({r.use.rateOf, r.use.name, r.use.kind});
    }
    return out;
}

} // namespace sph
