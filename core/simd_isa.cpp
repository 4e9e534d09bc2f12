#include "core/simd_isa.hpp"

#include <atomic>
#include <cstdlib>
#include <string>

namespace sph {
namespace {

std::atomic<bool>& portableForced() {
    static std::atomic<bool> forced = [] {
        const char* v = std::getenv("SPH_PAIR_ISA");
        return v && std::string(v) == "portable";
    }();
    return forced;
}

std::atomic<bool>& scalarForced() {
    static std::atomic<bool> forced = [] {
        const char* v = std::getenv("SPH_PAIR_ISA");
        return v && std::string(v) == "scalar";
    }();
    return forced;
}

} // namespace

bool avx512PairKernels() {
    static const bool cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                            __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
    return cpu && !portableForced().load(std::memory_order_relaxed);
}

void forcePortablePairKernel(bool on) {
    portableForced().store(on, std::memory_order_relaxed);
}

bool scalarPairLoops() {
    return scalarForced().load(std::memory_order_relaxed);
}

void forceScalarPairLoops(bool on) {
    scalarForced().store(on, std::memory_order_relaxed);
}

} // namespace sph
