#include "core/simd_isa.hpp"

#include <atomic>
#include <cstdlib>
#include <string>

namespace sph {
namespace {

constexpr PairIsa kAll[] = {PairIsa::Scalar, PairIsa::Portable, PairIsa::Avx2, PairIsa::Avx512};

// SPH_PAIR_ISA, read once: -1 when unset or not a build's name.
int requestedByEnvironment() {
    static const int requested = [] {
        const char* v = std::getenv("SPH_PAIR_ISA");
        if (!v) return -1;
        for (PairIsa isa : kAll)
            if (std::string(v) == pairIsaName(isa)) return static_cast<int>(isa);
        return -1;
    }();
    return requested;
}

std::atomic<int>& forced() {
    static std::atomic<int> isa{-1};
    return isa;
}

} // namespace

const char* pairIsaName(PairIsa isa) {
    switch (isa) {
    case PairIsa::Scalar:
        return "scalar";
    case PairIsa::Portable:
        return "portable";
    case PairIsa::Avx2:
        return "avx2";
    case PairIsa::Avx512:
        return "avx512";
    }
    return "?";
}

bool cpuRuns(PairIsa isa) {
#ifdef SPH_LANES_PORTABLE_ONLY
    if (isa == PairIsa::Avx2 || isa == PairIsa::Avx512) return false;
#endif
    static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                               __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
    static const bool avx2 = __builtin_cpu_supports("avx2");
    switch (isa) {
    case PairIsa::Avx512:
        return avx512;
    case PairIsa::Avx2:
        return avx2;
    default:
        return true;
    }
}

PairIsa pairIsa() {
    int want = forced().load(std::memory_order_relaxed);
    if (want < 0) want = requestedByEnvironment();
    if (want < 0) want = static_cast<int>(PairIsa::Avx512);
    while (!cpuRuns(static_cast<PairIsa>(want)))
        --want;
    return static_cast<PairIsa>(want);
}

std::optional<const char*> unknownPairIsaRequest() {
    const char* v = std::getenv("SPH_PAIR_ISA");
    if (v && *v && requestedByEnvironment() < 0) return v; // (set but empty: as unset)
    return std::nullopt;
}

void forcePairIsa(std::optional<PairIsa> isa) {
    forced().store(isa ? static_cast<int>(*isa) : -1, std::memory_order_relaxed);
}

bool scalarPairLoops() {
    return pairIsa() == PairIsa::Scalar;
}

} // namespace sph
