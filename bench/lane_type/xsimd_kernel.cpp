// gcc_vectors.cpp's sum with xsimd 8 (Debian's libxsimd-dev): the cubic spline's shape written out, as
// kernels/cubic_spline.hpp has it. Compiled with -mavx512f -mavx512bw -mavx512dq -mavx512vl: xsimd takes its
// architecture from the translation unit's flags.
#include <xsimd/xsimd.hpp>

#include <cstddef>

double xsimdLanes(const double* r, const double* m, std::size_t n, double h) {
    using B = xsimd::batch<double, xsimd::avx512bw>;
    B sum(0.0), sumH(0.0);
    const B hv(h), hInv = B(1.0) / hv, sigma(1.0 / 3.141592653589793);
    const B norm = sigma * hInv * hInv * hInv;
    for (std::size_t k = 0; k < n; k += 8) {
        const B rr = B::load_unaligned(r + k), mm = B::load_unaligned(m + k);
        const B q = xsimd::select(rr < B(2.0) * hv, xsimd::min(rr * hInv, B(2.0)), B(2.0));
        const B a = B(2.0) - q;
        const B fIn = B(1.0) + q * q * (B(-1.5) + B(0.75) * q), dIn = q * (B(-3.0) + B(2.25) * q);
        const B fOut = B(0.25) * a * a * a, dOut = B(-0.75) * a * a;
        const auto inner = q < B(1.0);
        const B w = norm * xsimd::select(inner, fIn, fOut), dw = norm * hInv * xsimd::select(inner, dIn, dOut);
        sum += mm * w;
        sumH += mm * (B(3.0) * w + rr * dw);
    }
    return xsimd::hadd(sum) + xsimd::hadd(sumH);
}
