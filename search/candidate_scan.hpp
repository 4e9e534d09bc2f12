#pragma once
/// @file
/// @brief The inner loop of the sorted-cell search: test a contiguous range of sorted candidates against one
/// particle and append the hits. Three versions, the best the CPU has chosen at run time (so the default build runs
/// on any x86-64): a portable branch-free scalar loop; AVX2, 4 doubles / 8 floats at once, hits compacted with a
/// shuffle table; AVX-512, 8 doubles / 16 floats, hits compacted with a register compress. All evaluate exactly the
/// expression of pairDistance2 (no FMA, axis 0 first), so their neighbour sets are bit-identical.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/box.hpp"

namespace sph {

/// @brief What a scan reads: sorted coordinates and radii, the sorted-to-input map, and the query particle.
template <int Dim, class Real>
struct ScanQuery {
    std::array<const Real*, Dim> xs;
    const Real* rs;
    const std::uint32_t* order; // sorted position -> input index (nullptr when the identity)
    std::array<Real, Dim> xi;
    Real ri;
    std::uint32_t self; // input index of the query particle
    bool half;          // keep only neighbours with a larger input index
    std::array<bool, Dim> periodic;
    std::array<Real, Dim> length; // box lengths on periodic axes
};

/// @brief A range [begin, end) of sorted candidates.
struct CandidateRange {
    std::size_t begin, end;
};

/// @brief Writes the hits among the candidate ranges at w (room for their total length + 16 entries needed);
/// returns the new end.
template <int Dim, class Real, bool Uniform>
std::uint32_t* scanCandidatesScalar(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                                    std::uint32_t* w);

/// @brief AVX2 version; call only when scanIsa() >= ScanIsa::Avx2.
template <int Dim, class Real, bool Uniform>
std::uint32_t* scanCandidatesAvx2(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                                  std::uint32_t* w);

/// @brief AVX-512 version; call only when scanIsa() == ScanIsa::Avx512.
template <int Dim, class Real, bool Uniform>
std::uint32_t* scanCandidatesAvx512(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                                    std::uint32_t* w);

/// @brief The instruction sets of the scan, in increasing order.
enum class ScanIsa { Portable, Avx2, Avx512 };

/// @brief The scan the search uses: the best the CPU has (checked once), capped by setScanIsaLimit() or by the
/// environment variable SPH_SCAN_ISA = portable | avx2 | avx512 (read once).
ScanIsa scanIsa();

/// @brief Calls f(std::bool_constant<Uniform>{}, std::integral_constant<ScanIsa, Isa>{}) for `uniform` and the scan's
/// instruction set chosen at run time (scanIsa()): the one dispatch of the cell searches' templated scans.
template <class F>
decltype(auto) dispatchScan(bool uniform, F&& f) {
    const ScanIsa isa = scanIsa();
    auto withIsa = [&](auto u) -> decltype(auto) {
        if (isa == ScanIsa::Avx512) return f(u, std::integral_constant<ScanIsa, ScanIsa::Avx512>{});
        if (isa == ScanIsa::Avx2) return f(u, std::integral_constant<ScanIsa, ScanIsa::Avx2>{});
        return f(u, std::integral_constant<ScanIsa, ScanIsa::Portable>{});
    };
    return uniform ? withIsa(std::true_type{}) : withIsa(std::false_type{});
}

/// @brief Caps the scan's instruction set (tests run every path this way; ScanIsa::Avx512 lifts the cap).
void setScanIsaLimit(ScanIsa limit);

} // namespace sph
