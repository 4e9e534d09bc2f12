#include "distributed/partition.hpp"

#include <zoltan.h>

#include <algorithm>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace sph {
namespace {

template <int Dim>
struct Objects {
    std::array<std::span<const double>, Dim> x;
    std::span<const double> weight;
};

void check(int rc, const char* call) {
    if (rc != ZOLTAN_OK)
        throw InvalidState(std::string("distributed run: Zoltan's ") + call + " failed (" +
                           (rc == ZOLTAN_WARN     ? "ZOLTAN_WARN"
                            : rc == ZOLTAN_MEMERR ? "ZOLTAN_MEMERR"
                                                  : "ZOLTAN_FATAL") +
                           ")");
}

template <int Dim>
int count(void* data, int* ierr) {
    *ierr = ZOLTAN_OK;
    return static_cast<int>(static_cast<Objects<Dim>*>(data)->weight.size());
}

template <int Dim>
void list(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int wdim, float* w, int* ierr) {
    const auto& o = *static_cast<Objects<Dim>*>(data);
    for (std::size_t i = 0; i < o.weight.size(); ++i) {
        gids[i] = lids[i] = static_cast<ZOLTAN_ID_TYPE>(i); // the ids are not used: only the cuts are kept
        if (wdim > 0) w[i] = static_cast<float>(o.weight[i]);
    }
    *ierr = ZOLTAN_OK;
}

template <int Dim>
int dimension(void*, int* ierr) {
    *ierr = ZOLTAN_OK;
    return Dim;
}

template <int Dim>
void geometry(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int dim, double* out, int* ierr) {
    const auto& o = *static_cast<Objects<Dim>*>(data);
    for (int k = 0; k < n; ++k)
        for (int d = 0; d < dim; ++d)
            out[k * dim + d] = o.x[static_cast<std::size_t>(d)][lids[k]];
    *ierr = ZOLTAN_OK;
}

} // namespace

template <int Dim>
Partition<Dim>::Partition(MPI_Comm comm, const std::array<std::span<const double>, Dim>& x,
                          std::span<const double> weight) {
    static const bool initialised = [] {
        float version = 0;
        return Zoltan_Initialize(0, nullptr, &version) == ZOLTAN_OK;
    }();
    if (!initialised) throw InvalidState("distributed run: Zoltan_Initialize failed");
    zz_ = Zoltan_Create(comm);
    if (!zz_) throw InvalidState("distributed run: Zoltan_Create failed");
    for (const auto& [key, value] : {std::pair{"DEBUG_LEVEL", "0"},
                                     {"LB_METHOD", "RCB"},
                                     {"KEEP_CUTS", "1"},    // owner() and ranksMeeting() read the cuts
                                     {"AVERAGE_CUTS", "1"}, // a cut halfway between the points either side of it
                                     {"RCB_REUSE", "0"},
                                     {"NUM_GID_ENTRIES", "1"},
                                     {"NUM_LID_ENTRIES", "1"},
                                     {"OBJ_WEIGHT_DIM", "1"},
                                     {"RETURN_LISTS", "NONE"}})
        check(Zoltan_Set_Param(zz_, key, value), "Zoltan_Set_Param");
    Objects<Dim> objects{x, weight};
    Zoltan_Set_Num_Obj_Fn(zz_, count<Dim>, &objects);
    Zoltan_Set_Obj_List_Fn(zz_, list<Dim>, &objects);
    Zoltan_Set_Num_Geom_Fn(zz_, dimension<Dim>, &objects);
    Zoltan_Set_Geom_Multi_Fn(zz_, geometry<Dim>, &objects);
    int changes = 0, gidEntries = 0, lidEntries = 0, imports = 0, exports = 0;
    ZOLTAN_ID_PTR importG = nullptr, importL = nullptr, exportG = nullptr, exportL = nullptr;
    int *importP = nullptr, *importTo = nullptr, *exportP = nullptr, *exportTo = nullptr;
    const int rc = Zoltan_LB_Partition(zz_, &changes, &gidEntries, &lidEntries, &imports, &importG, &importL, &importP,
                                       &importTo, &exports, &exportG, &exportL, &exportP, &exportTo);
    Zoltan_LB_Free_Part(&importG, &importL, &importP, &importTo);
    Zoltan_LB_Free_Part(&exportG, &exportL, &exportP, &exportTo);
    if (rc != ZOLTAN_OK) Zoltan_Destroy(&zz_);
    check(rc, "Zoltan_LB_Partition");
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    procs_.resize(static_cast<std::size_t>(ranks));
    parts_.resize(static_cast<std::size_t>(ranks));
    // This rank's domain: its part (one per rank, numbered as the ranks). Unknown, it is empty and nothing inside.
    int rank = 0, ndim = 0;
    MPI_Comm_rank(comm, &rank);
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    const bool known = Zoltan_RCB_Box(zz_, rank, &ndim, &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2]) == ZOLTAN_OK;
    for (int d = 0; d < Dim; ++d) {
        ownLo_[static_cast<std::size_t>(d)] = known ? lo[d] : std::numeric_limits<double>::infinity();
        ownHi_[static_cast<std::size_t>(d)] = known ? hi[d] : -std::numeric_limits<double>::infinity();
    }
}

template <int Dim>
Partition<Dim>::~Partition() {
    if (zz_) Zoltan_Destroy(&zz_);
}

template <int Dim>
int Partition<Dim>::owner(const std::array<double, Dim>& x) const {
    double c[3] = {0, 0, 0};
    for (int d = 0; d < Dim; ++d)
        c[d] = x[static_cast<std::size_t>(d)];
    int proc = -1, part = -1;
    check(Zoltan_LB_Point_PP_Assign(zz_, c, &proc, &part), "Zoltan_LB_Point_PP_Assign");
    return proc;
}

template <int Dim>
void Partition<Dim>::ranksMeeting(const std::array<double, Dim>& lo, const std::array<double, Dim>& hi,
                                  std::vector<int>& out) const {
    double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    for (int d = 0; d < Dim; ++d)
        a[d] = lo[static_cast<std::size_t>(d)], b[d] = hi[static_cast<std::size_t>(d)];
    int nprocs = 0, nparts = 0;
    check(Zoltan_LB_Box_PP_Assign(zz_, a[0], a[1], a[2], b[0], b[1], b[2], procs_.data(), &nprocs, parts_.data(),
                                  &nparts),
          "Zoltan_LB_Box_PP_Assign");
    for (int k = 0; k < nprocs; ++k)
        if (std::find(out.begin(), out.end(), procs_[static_cast<std::size_t>(k)]) == out.end())
            out.push_back(procs_[static_cast<std::size_t>(k)]);
}

template class Partition<1>;
template class Partition<2>;
template class Partition<3>;

} // namespace sph
