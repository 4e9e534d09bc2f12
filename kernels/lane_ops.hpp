#pragma once
/// @file
/// @brief The operations by which the kernels' shapes choose, clamp and exponentiate, for plain numbers. The lane types
/// of the vectorised pair kernels (core/simd_lanes.inc) provide the same names, so one kernel source serves a number
/// and a register of lanes: ifElse(c, a, b) is c ? a : b, minOf and maxOf are std::min and std::max (the same operand
/// returned on ties and NaN, so the same bits), expOf is std::exp.
#include <cmath>
#include <concepts>

namespace sph {

template <std::floating_point Real>
constexpr Real ifElse(bool c, Real a, Real b) {
    return c ? a : b;
}

template <std::floating_point Real>
constexpr Real minOf(Real a, Real b) {
    return b < a ? b : a;
}

template <std::floating_point Real>
constexpr Real maxOf(Real a, Real b) {
    return a < b ? b : a;
}

template <std::floating_point Real>
Real expOf(Real x) {
    return std::exp(x);
}

} // namespace sph
