#pragma once
/// @file
/// @brief Builds a CSR neighbour list in parallel with one pass over the candidates: every thread appends the rows
/// of its contiguous chunk to its own buffer, then the rows are copied into place after a prefix sum of the counts.
/// The rows' contents do not depend on the thread count, so neither does the list.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>
#include <utility>
#include <vector>

#include <omp.h>

#include "core/parallel.hpp"
#include "search/neighbour_list.hpp"

namespace sph {

/// @brief AlignedAllocator whose resize leaves new entries uninitialised (default-initialised): a buffer that is
/// always written before it is read then costs no zero-fill, and its pages are touched only as they are written (the
/// first search of a large scene spent most of its time zeroing and faulting in the row buffers' growth).
template <class T>
struct UninitialisedAllocator : AlignedAllocator<T> {
    template <class U>
    struct rebind {
        using other = UninitialisedAllocator<U>;
    };
    UninitialisedAllocator() noexcept = default;
    template <class U>
    UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U; // default-initialised: no zero-fill
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

/// @brief A growable array of indices without zero-fill, so a search can reserve room for a candidate range and
/// write it branch-free (write, then advance by the test's 0/1 result).
class alignas(64) RowBuffer { // one cache line of its own: threads commit to their buffers concurrently
public:
    std::size_t size() const { return size_; }
    const std::uint32_t* data() const { return data_.data(); }
    void clear() { size_ = 0; }
    std::size_t capacityBytes() const { return data_.capacity() * sizeof(std::uint32_t); }
    void push_back(std::uint32_t j) {
        reserveMore(1);
        data_[size_++] = j;
    }
    /// @brief Guarantees room for k more entries; returns the write cursor.
    std::uint32_t* reserveMore(std::size_t k) {
        if (size_ + k > data_.size()) data_.resize(std::max(2 * data_.size(), size_ + k + 1024));
        return data_.data() + size_;
    }
    /// @brief Commits entries written through the cursor returned by reserveMore.
    void commit(const std::uint32_t* end) { size_ = static_cast<std::size_t>(end - data_.data()); }

private:
    std::vector<std::uint32_t, UninitialisedAllocator<std::uint32_t>> data_;
    std::size_t size_ = 0;
};

class ListAssembler {
public:
    using Buffer = RowBuffer;

    /// @brief Fills `out` with n rows. rowFn(s, buffer) appends the neighbours of the s-th processed particle to
    /// the buffer; row_of[s] (optional) names the row it belongs to, so a variant may visit particles in its own
    /// spatial order.
    template <class RowFn>
    void assemble(std::size_t n, NeighbourList& out, ListKind kind, RowFn&& rowFn,
                  const std::uint32_t* row_of = nullptr) {
        assembleWithState(
            n, out, kind, [] { return 0; }, [&](std::size_t s, Buffer& buf, int&) { rowFn(s, buf); }, row_of);
    }

    /// @brief As assemble, with a per-thread state made by makeState() and passed to rowFn(s, buffer, state):
    /// a variant can cache what consecutive particles share (e.g. the candidate ranges of their cell).
    template <class MakeState, class RowFn>
    void assembleWithState(std::size_t n, NeighbourList& out, ListKind kind, MakeState&& makeState, RowFn&& rowFn,
                           const std::uint32_t* row_of = nullptr) {
        out.kind = kind;
        out.offsets.resize(n + 1); // every entry is written below: no need to clear
        out.offsets[0] = 0;
        starts_.resize(n);
        const int threads = std::max(1, omp_get_max_threads());
        if (static_cast<int>(buffers_.size()) < threads) buffers_.resize(static_cast<std::size_t>(threads));
        parallelRegion([&] {
            const int t = omp_get_thread_num();
            const int nt = omp_get_num_threads();
            const std::size_t s0 = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
            const std::size_t s1 = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
            Buffer& buf = buffers_[static_cast<std::size_t>(t)];
            buf.clear();
            auto state = makeState();
            for (std::size_t s = s0; s < s1; ++s) {
                const std::size_t before = buf.size();
                rowFn(s, buf, state);
                const std::size_t row = row_of ? row_of[s] : s;
                starts_[s] = before;
                out.offsets[row + 1] = buf.size() - before;
            }
#pragma omp barrier
#pragma omp single
            {
                for (std::size_t i = 0; i < n; ++i)
                    out.offsets[i + 1] += out.offsets[i];
                // Room for the rows to grow by an eighth without moving the list: a move holds the old and the new
                // list side by side (the run's peak memory). The room is not written, so it is not resident.
                const std::size_t total = out.offsets[n];
                if (total > out.indices.capacity()) out.indices.reserve(total + total / 8);
                out.indices.resize(total);
            }
            if (!row_of) { // rows s0..s1 are contiguous in the list as in the buffer: one copy
                if (buf.size())
                    std::memcpy(out.indices.data() + out.offsets[s0], buf.data(), buf.size() * sizeof(std::uint32_t));
            } else {
                for (std::size_t s = s0; s < s1; ++s) {
                    const std::size_t row = row_of[s];
                    const std::size_t len = out.offsets[row + 1] - out.offsets[row];
                    if (len)
                        std::memcpy(out.indices.data() + out.offsets[row], buf.data() + starts_[s],
                                    len * sizeof(std::uint32_t));
                }
            }
        });
    }

    /// @brief Bytes held by the per-thread buffers and the row starts.
    std::size_t memoryBytes() const {
        std::size_t bytes = starts_.capacity() * sizeof(std::size_t);
        for (const auto& b : buffers_)
            bytes += b.capacityBytes();
        return bytes;
    }

private:
    std::vector<Buffer> buffers_;
    std::vector<std::size_t> starts_;
};

} // namespace sph
