#pragma once
/// @file
/// @brief x^e for an exponent fixed during a pass: by repeated squaring when e is a whole number (the Tait equation's
/// gamma = 7 and its sound speed's (gamma - 1)/2 = 3: four and two multiplications instead of a pow per particle), else
/// std::pow. The product of e factors errs by at most (e - 1) u relative (u = eps / 2, first order; 6.7e-16 for e = 7,
/// tests/physics/common/real_power_test.cpp), against std::pow's < 1 ulp: both far below the density's own error in a
/// weakly compressible step.
#include <cmath>
#include <cstdint>

namespace sph {

class RealPower {
public:
    explicit RealPower(double exponent)
        : e_(exponent), whole_(exponent == std::floor(exponent) && std::abs(exponent) <= 64),
          k_(whole_ ? static_cast<std::int64_t>(std::abs(exponent)) : 0) {}

    template <class Real>
    Real operator()(Real x) const {
        if (!whole_) return std::pow(x, Real(e_));
        Real result = 1, base = x;
        for (std::int64_t k = k_; k > 0; k >>= 1) { // x^k by the bits of k, lowest first
            if (k & 1) result *= base;
            if (k > 1) base *= base;
        }
        return e_ < 0 ? Real(1) / result : result;
    }

private:
    double e_;
    bool whole_;
    std::int64_t k_;
};

} // namespace sph
