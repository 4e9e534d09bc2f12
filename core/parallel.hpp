#pragma once
/// @file
/// @brief Parallel loops that cost nothing when they run on one thread. An OpenMP parallel region costs libgomp a
/// team and a barrier whose futex system call it makes even on a team of one: 1.2 us per region on this project's
/// virtual machines, so the 27 regions of a small scene's step were most of its 45 us fixed cost (docs/performance.md,
/// "Small scenes"). Where a region would run on one thread (OMP_NUM_THREADS=1, a step below
/// SimulationSetup::serialBelowPairs, or a call from inside a region) these run the loop as plain code on the calling
/// thread instead, in the order a team of one would: the results do not change.
#include <omp.h>

#include <cstdint>

namespace sph {

/// Whether a parallel region started here would run on the calling thread alone.
inline bool oneThreadHere() {
    return omp_get_max_threads() == 1 || omp_in_parallel();
}

/// body(i) for i in [begin, end): `#pragma omp parallel for schedule(static)` when `parallel` and more than one
/// thread is available, else a plain loop.
template <class Body>
void parallelFor(std::int64_t begin, std::int64_t end, Body&& body, bool parallel = true) {
    if (!parallel || oneThreadHere()) {
        for (std::int64_t i = begin; i < end; ++i)
            body(i);
        return;
    }
#pragma omp parallel for schedule(static)
    for (std::int64_t i = begin; i < end; ++i)
        body(i);
}

/// Iterations handed out at a time by the dynamic loops: `largest`, or fewer where a loop of `count` would give each
/// thread fewer than 16 chunks (a 2,000-particle scene's 8 chunks of 256 rows left one of 2 threads idle for a quarter
/// of each pair loop), but not fewer than `smallest`. Any chunk gives the same results: each iteration writes only its
/// own rows.
inline int dynamicChunk(std::int64_t count, int largest = 256, int smallest = 16) {
    const std::int64_t perThread = count / (16 * static_cast<std::int64_t>(omp_get_max_threads()));
    return static_cast<int>(perThread < smallest ? smallest : perThread > largest ? largest : perThread);
}

/// As parallelFor with `schedule(dynamic, dynamicChunk(end - begin))`: for rows of uneven cost (pair loops).
template <class Body>
void parallelForDynamic(std::int64_t begin, std::int64_t end, Body&& body, bool parallel = true) {
    if (!parallel || oneThreadHere()) {
        for (std::int64_t i = begin; i < end; ++i)
            body(i);
        return;
    }
    const int chunk = dynamicChunk(end - begin);
#pragma omp parallel for schedule(dynamic, chunk)
    for (std::int64_t i = begin; i < end; ++i)
        body(i);
}

/// As parallelForDynamic with per-thread scratch space: body(i, scratch), the scratch made by make() once on each
/// thread that runs part of the loop (so a row's buffers are allocated once per thread, not once per row); at most
/// `chunk` iterations at a time (blocks of several particles take fewer), as dynamicChunk says.
template <class Make, class Body>
void parallelForDynamicWith(std::int64_t begin, std::int64_t end, Make&& make, Body&& body, bool parallel = true,
                            int chunk = 256) {
    if (!parallel || oneThreadHere()) {
        auto scratch = make();
        for (std::int64_t i = begin; i < end; ++i)
            body(i, scratch);
        return;
    }
    const int slice = dynamicChunk(end - begin, chunk, chunk / 16 > 1 ? chunk / 16 : 1);
#pragma omp parallel
    {
        auto scratch = make();
#pragma omp for schedule(dynamic, slice)
        for (std::int64_t i = begin; i < end; ++i)
            body(i, scratch);
    }
}

/// body() once per thread of a team (`#pragma omp parallel`), or once on the calling thread when the team would have
/// one: orphaned `omp for`, `single` and `barrier` constructs inside body then run as on a team of one.
template <class Body>
void parallelRegion(Body&& body, bool parallel = true) {
    if (!parallel || oneThreadHere()) {
        body();
        return;
    }
#pragma omp parallel
    body();
}

} // namespace sph
