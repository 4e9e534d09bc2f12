#pragma once
/// @file
/// @brief Agreeing on a failure (internal to distributed/): what fails on one rank ends every rank alike, never with
/// some ranks waiting for the others at their next collective call.
#include <mpi.h>

#include <exception>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "core/error.hpp"
#include "engine/simulation.hpp" // HealthCheckFailed

namespace sph {

/// @brief Runs f on every rank of comm; if it threw on any, every rank throws the lowest failing rank's error, its
/// kind kept (HealthCheckFailed with its cause, InvalidArgument, else InvalidState) and its message prefixed "rank r
/// of P: " when there are several ranks. Collective: every rank must call it at the same point.
///
/// Inside f, failedElsewhere(comm, agreed) may mark the collective calls f makes (the halo exchanges of an
/// evaluation): a rank that failed before one of them is in this function's agreement while the others are at that
/// call; failedElsewhere takes part in the same agreement, records the failing rank in `agreed` and throws, and this
/// function, given &agreed, then takes the failing rank from it instead of agreeing a second time.
template <class F>
auto collectively(MPI_Comm comm, F&& f, int* agreed = nullptr) -> decltype(f()) {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    enum Kind : int { None, Argument, State, Health };
    int kind = None, cause = 0;
    std::string what;
    std::optional<std::conditional_t<std::is_void_v<decltype(f())>, int, decltype(f())>> result;
    try {
        if constexpr (std::is_void_v<decltype(f())>)
            f(), result = 0;
        else
            result = f();
    } catch (const HealthCheckFailed& e) {
        kind = Health, cause = static_cast<int>(e.cause()), what = e.what();
    } catch (const InvalidArgument& e) {
        kind = Argument, what = e.what();
    } catch (const std::exception& e) { // sph::Error and what the standard library throws (a full disk, no memory)
        kind = State, what = e.what();
    }
    const int mine = kind == None ? ranks : rank;
    int first = ranks;
    if (agreed != nullptr && *agreed >= 0)
        first = std::exchange(*agreed, -1); // failedElsewhere agreed already
    else
        MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == ranks) {
        if constexpr (std::is_void_v<decltype(f())>)
            return;
        else
            return std::move(*result);
    }
    int head[3] = {kind, cause, static_cast<int>(what.size())};
    MPI_Bcast(head, 3, MPI_INT, first, comm);
    what.resize(static_cast<std::size_t>(head[2]));
    MPI_Bcast(what.data(), head[2], MPI_CHAR, first, comm);
    const std::string message =
        ranks > 1 ? "rank " + std::to_string(first) + " of " + std::to_string(ranks) + ": " + what : what;
    if (head[0] == Health) throw HealthCheckFailed(static_cast<HealthCheckFailed::Cause>(head[1]), message);
    if (head[0] == Argument) throw InvalidArgument(message);
    throw InvalidState(message);
}

/// @brief An agreement point inside collectively(comm, f, &agreed) (see there): returns when no rank failed before
/// it; otherwise records the lowest failing rank in `agreed` and throws (collectively then throws that rank's error).
inline void failedElsewhere(MPI_Comm comm, int& agreed) {
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    const int none = ranks;
    int first = ranks;
    MPI_Allreduce(&none, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == ranks) return;
    agreed = first;
    throw InvalidState("rank " + std::to_string(first) + " failed");
}

} // namespace sph
