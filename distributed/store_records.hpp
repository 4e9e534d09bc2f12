#pragma once
/// @file
/// @brief A store's particles as records of doubles, and sending records between ranks (internal to distributed/).
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/particles.hpp"

namespace sph::distributed_detail {

// The columns of a store, every component of every field in the store's order: a particle's record.
template <int Dim>
struct Columns {
    std::vector<double*> data;
    explicit Columns(Particles<Dim>& p) {
        for (const auto& name : p.fieldNames())
            for (int c = 0; c < componentCount(p.kind(name), Dim); ++c)
                data.push_back(p.data(name, c));
    }
    void pack(std::size_t i, std::vector<double>& out) const {
        for (const double* c : data)
            out.push_back(c[i]);
    }
    void pack(std::size_t i, double* record) const {
        for (std::size_t k = 0; k < data.size(); ++k)
            record[k] = data[k][i];
    }
    // Row k of this store from row i of `from`, a store with the same fields.
    void copyRow(std::size_t k, const Columns& from, std::size_t i) const {
        for (std::size_t c = 0; c < data.size(); ++c)
            data[c][k] = from.data[c][i];
    }
    void unpack(std::size_t i, const double* record) const {
        for (std::size_t k = 0; k < data.size(); ++k)
            data[k][i] = record[k];
    }
};

// An empty store of n particles with the fields of `like`, registered in its order.
template <int Dim>
Particles<Dim> sameFields(const Particles<Dim>& like, std::size_t n) {
    Particles<Dim> p(n);
    for (const auto& name : like.fieldNames())
        p.addField(name, like.kind(name));
    return p;
}

// Every rank sends send[q] to rank q; returns what arrived, in rank order, and how much from each (counts[q]).
template <class T>
std::vector<T> allToAll(MPI_Comm comm, const std::vector<std::vector<T>>& send, std::vector<int>& counts) {
    static_assert(std::is_same_v<T, double> || std::is_same_v<T, std::int64_t>);
    const MPI_Datatype type = std::is_same_v<T, double> ? MPI_DOUBLE : MPI_INT64_T;
    const int ranks = static_cast<int>(send.size());
    std::vector<int> sendCounts(static_cast<std::size_t>(ranks)), sendOffsets(sendCounts.size()),
        recvOffsets(sendCounts.size());
    counts.assign(sendCounts.size(), 0);
    std::vector<T> flat;
    for (int q = 0; q < ranks; ++q) {
        const auto& s = send[static_cast<std::size_t>(q)];
        sendOffsets[static_cast<std::size_t>(q)] = static_cast<int>(flat.size());
        sendCounts[static_cast<std::size_t>(q)] = static_cast<int>(s.size());
        flat.insert(flat.end(), s.begin(), s.end());
    }
    MPI_Alltoall(sendCounts.data(), 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    std::size_t total = 0;
    for (int q = 0; q < ranks; ++q) {
        recvOffsets[static_cast<std::size_t>(q)] = static_cast<int>(total);
        total += static_cast<std::size_t>(counts[static_cast<std::size_t>(q)]);
    }
    std::vector<T> got(total);
    MPI_Alltoallv(flat.data(), sendCounts.data(), sendOffsets.data(), type, got.data(), counts.data(),
                  recvOffsets.data(), type, comm);
    return got;
}

} // namespace sph::distributed_detail
