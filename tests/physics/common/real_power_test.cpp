// RealPower (physics/common/real_power.hpp): x^e by repeated squaring for a whole exponent, within its stated bound of
// the exact power (a product of e factors: (e - 1) u relative to first order, u = eps / 2), and std::pow itself for any
// other exponent.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "physics/common/real_power.hpp"

namespace sph {
namespace {

TEST(RealPower, WholeExponentsWithinTheirRoundingBound) {
    for (double e : {1.0, 2.0, 3.0, 7.0, 10.0}) {
        const RealPower power(e);
        const double u = 0.5 * std::numeric_limits<double>::epsilon();
        for (int k = 0; k <= 2000; ++k) {
            const double x = 0.9 + 0.2 * k / 2000.0; // the density ratios of weakly compressible water, and more
            const long double exact = std::pow(static_cast<long double>(x), static_cast<long double>(e));
            const double bound = (e - 1) * u * double(exact) * 1.0001 + 1e-300;
            EXPECT_LE(std::abs(double(power(x) - exact)), bound) << "x = " << x << ", e = " << e;
        }
    }
}

TEST(RealPower, OtherExponentsAreStdPow) {
    for (double e : {0.5, 3.5, 1.0 / 7, -0.3})
        EXPECT_EQ(RealPower(e)(1.0123), std::pow(1.0123, e)) << e;
    EXPECT_EQ(RealPower(-2)(2.0), 0.25);
    EXPECT_EQ(RealPower(0)(3.0), 1.0);
}

} // namespace
} // namespace sph
