// The lane type's choice (issue 18): the grad-h density sum sum_j m_j W, sum_j m_j (3 W + r dW/dr) of the cubic spline
// in 3-D over 4096 distances, 8 at a time on AVX-512, with sph's GCC-vector lanes (core/simd_lanes.inc, the kernel's
// own shape(), compiled under #pragma GCC target as the library does) against xsimd 8 (xsimd_kernel.cpp, the same
// arithmetic; xsimd needs its own translation unit compiled with -mavx512*). Not part of the build: run.sh compiles and
// runs it. ns per pair, 3 repetitions.
#include <immintrin.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "kernels/cubic_spline.hpp"

using namespace sph;

#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
namespace avx512 {
#include "core/simd_isa_avx512.inc"

#include "core/simd_lanes.inc"

__attribute__((noinline)) double gccVectors(const double* r, const double* m, std::size_t n, double h) {
    using V = Vec<double>;
    V sum(0.0), sumH(0.0);
    const V hv(h), hInv = V(1.0) / hv;
    for (std::size_t k = 0; k < n; k += 8) {
        V w, dw;
        const V rr = V::load(r + k), mm = V::load(m + k);
        CubicSpline<3>::evaluate(rr, hv, hInv, w, dw);
        sum += mm * w;
        sumH += mm * (V(3.0) * w + rr * dw);
    }
    double s = 0;
    for (int l = 0; l < 8; ++l)
        s += sum[l] + sumH[l];
    return s;
}
} // namespace avx512
#pragma GCC pop_options

double xsimdLanes(const double* r, const double* m, std::size_t n, double h); // xsimd_kernel.cpp

int main() {
    if (!__builtin_cpu_supports("avx512bw")) return std::puts("no AVX-512 on this CPU"), 0;
    const std::size_t n = 4096;
    std::vector<double> r(n), m(n, 1.0);
    for (std::size_t i = 0; i < n; ++i)
        r[i] = 2.4 * double(i % 97) / 97.0;
    const int reps = 20000;
    for (int rep = 0; rep < 3; ++rep) {
        double s1 = 0, s2 = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int it = 0; it < reps; ++it)
            s1 += avx512::gccVectors(r.data(), m.data(), n, 1.0 + 1e-9 * it);
        const auto t1 = std::chrono::steady_clock::now();
        for (int it = 0; it < reps; ++it)
            s2 += xsimdLanes(r.data(), m.data(), n, 1.0 + 1e-9 * it);
        const auto t2 = std::chrono::steady_clock::now();
        const double pairs = double(reps) * double(n);
        std::printf("GCC vectors %.3f ns/pair, xsimd %.3f ns/pair (sums %.9g, %.9g)\n",
                    std::chrono::duration<double>(t1 - t0).count() / pairs * 1e9,
                    std::chrono::duration<double>(t2 - t1).count() / pairs * 1e9, s1, s2);
    }
}
