// What a step advances, derived from the passes' declarations (physics/integrated_fields.hpp): each declared rate
// advances its field, a field another pass sets outright is not advanced, boundary-only writes do not count, at most
// one drift of the positions, and no drift beside a pass that keeps the particles fixed.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "physics/integrated_fields.hpp"

using namespace sph;

namespace {

bool advances(const IntegratedFields& f, std::string_view value, std::string_view rate) {
    return std::ranges::any_of(f.others, [&](const IntegratedField& a) { return a.value == value && a.rate == rate; });
}

std::string errorOf(const std::vector<Pass>& passes) {
    try {
        integratedFields(passes);
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    return "no error";
}

} // namespace

TEST(IntegratedFields, WaterPipelineAdvancesPositionVelocityAndDensity) {
    const auto f =
        integratedFields({ContinuityDensity{}, EquationOfState{}, WallPressure{}, Momentum{}, DensityDiffusion{}});
    EXPECT_TRUE(f.positions);
    EXPECT_TRUE(f.drift.empty());
    EXPECT_TRUE(f.kick.empty());
    // The wall pass sets the walls' density and pressure only: the fluid's density is still integrated, once.
    ASSERT_EQ(f.others.size(), 2u);
    EXPECT_TRUE(advances(f, field::velocity, field::acceleration));
    EXPECT_TRUE(advances(f, field::density, field::density_rate));
}

TEST(IntegratedFields, SummationDensitySupersedesTheContinuityRate) {
    const auto f = integratedFields({SummationDensity{}, ContinuityDensity{}, EquationOfState{}, Momentum{}});
    EXPECT_FALSE(advances(f, field::density, field::density_rate));
    EXPECT_TRUE(advances(f, field::velocity, field::acceleration));
}

TEST(IntegratedFields, GasSchemeAdvancesEnergyAndSmoothingLengthRate) {
    SmoothingLengthUpdate rate;
    rate.mode = SmoothingLengthMode::Rate;
    const auto f = integratedFields({ContinuityDensity{}, rate, EquationOfState{}, Momentum{}, Energy{}});
    EXPECT_TRUE(advances(f, field::internal_energy, field::internal_energy_rate));
    EXPECT_TRUE(advances(f, field::smoothing_length, field::smoothing_length_rate));
    // h from the density: set outright, no rate.
    const auto g = integratedFields({SummationDensity{}, SmoothingLengthUpdate{}, EquationOfState{}, Momentum{}});
    EXPECT_FALSE(std::ranges::any_of(g.others, [](const auto& a) { return a.value == field::smoothing_length; }));
}

TEST(IntegratedFields, PassesThatSetAndAdvanceTheirOwnFieldKeepIt) {
    // EDAC writes the pressure (it creates it) and its rate; the switch its alpha and the alpha's rate.
    const auto f = integratedFields({SummationDensity{}, Edac{}, Momentum{}});
    EXPECT_TRUE(advances(f, field::pressure, field::pressure_rate));
    const auto g = integratedFields({GradhDensity{}, ViscositySwitch{}, GasForce{}});
    EXPECT_TRUE(advances(g, field::viscosity_alpha, field::viscosity_alpha_rate));
    EXPECT_TRUE(advances(g, field::internal_energy, field::internal_energy_rate));
}

TEST(IntegratedFields, DriftsAndKicks) {
    const auto x = integratedFields({SummationDensity{}, EquationOfState{}, Momentum{}, Xsph{}});
    EXPECT_EQ(x.drift, field::xsph_correction);
    const auto t = integratedFields({SummationDensity{}, EquationOfState{}, Momentum{}, TransportVelocity{}});
    EXPECT_EQ(t.kick, field::transport_acceleration);
    const std::string two = errorOf({SummationDensity{}, EquationOfState{}, Momentum{}, Xsph{}, ParticleShifting{}});
    EXPECT_NE(two.find("'xsph' and 'particle_shifting' both correct the drift velocity"), std::string::npos) << two;
}

TEST(IntegratedFields, FixedNodesAdvanceTheirMassNotTheirPositions) {
    const auto f = integratedFields({ContinuityDensity{}, EquationOfState{}, EulerianAdvection{}});
    EXPECT_FALSE(f.positions);
    EXPECT_TRUE(advances(f, field::mass, field::mass_rate));
    const std::string moved = errorOf({ContinuityDensity{}, EquationOfState{}, EulerianAdvection{}, Xsph{}});
    EXPECT_NE(moved.find("the eulerian pass keeps the particles fixed, and the field 'xsph_correction' (pass 'xsph')"),
              std::string::npos)
        << moved;
}

TEST(IntegratedFields, ElasticStressAdvancesTheTensor) {
    const auto f = integratedFields({ContinuityDensity{}, EquationOfState{}, ElasticStress{}, StressMomentum{}});
    EXPECT_TRUE(advances(f, field::deviatoric_stress, field::deviatoric_stress_rate));
    const auto it = std::ranges::find_if(f.others, [](const auto& a) { return a.value == field::deviatoric_stress; });
    ASSERT_NE(it, f.others.end());
    EXPECT_EQ(it->kind, FieldKind::Tensor);
}

// Every rate a pass type declares names a field that some pass reads or writes, or one the store always has: a typo in
// a declaration would advance a field nothing else knows.
TEST(IntegratedFields, EveryDeclaredRateAdvancesAKnownField) {
    std::vector<std::string_view> known{field::position, field::velocity,         field::mass,
                                        field::density,  field::smoothing_length, field::internal_energy};
    std::vector<FieldUse> rates;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (
            [&] {
                for (const auto& u : std::variant_alternative_t<I, Pass>{}.fields()) {
                    known.push_back(u.name);
                    if (!u.rateOf.empty()) rates.push_back(u);
                }
            }(),
            ...);
    }
    (std::make_index_sequence<std::variant_size_v<Pass>>{});
    EXPECT_GE(rates.size(), 8u);
    for (const auto& r : rates) {
        EXPECT_TRUE(r.written) << r.name;
        EXPECT_NE(std::ranges::find(known, r.rateOf), known.end()) << r.name << " advances unknown " << r.rateOf;
    }
}
