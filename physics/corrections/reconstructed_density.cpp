#include "physics/corrections/reconstructed_density.hpp"

#include <cstring>
#include <string>

#include <Eigen/Dense>

#include "core/aligned_allocator.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string ReconstructedDensity::describe() const {
    return "";
}

std::vector<FieldUse> ReconstructedDensity::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, true}};
}

namespace {

// Below this reciprocal condition number of M_i (of order 1 in the bulk, with P scaled by h) the reconstruction
// carries fewer than about six correct digits in double.
constexpr double kMinRcond = 1e-10;

} // namespace

/// The pair body: accumulates the moment matrix and sum_j m_j P_ij W_ij, then solves for the corrected density.
template <class K, int Dim, class Real>
struct ReconstructionBody {
    static constexpr int N = Dim + 1;
    struct Acc {
        double M[N * N]; // moment matrix (symmetric; the full square is kept for simplicity)
        double q[N];     // sum_j m_j P_ij W_ij
    };
    const Real* m;
    const Real* rho;
    const Real* h;
    Real* out;
    double* rcond;
    Acc begin(std::size_t) const { return Acc{}; }
    static void add(Acc& a, const double* P, double vw, double mw) {
        for (int r = 0; r < N; ++r) {
            for (int c = 0; c < N; ++c)
                a.M[r * N + c] += vw * P[r] * P[c];
            a.q[r] += mw * P[r];
        }
    }
    void pair(std::size_t, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
        double P[N];
        P[0] = 1;
        for (int d = 0; d < Dim; ++d)
            P[d + 1] = -double(g.dx[d]) / double(g.h); // (x_j - x_i) / h_ij
        add(a, P, double(m[j]) / double(rho[j]) * double(g.w), double(m[j]) * double(g.w));
    }
    void end(std::size_t i, Acc& a) const {
        const double P[N] = {1};
        const double w0 = double(K::W(Real(0), h[i]));
        add(a, P, double(m[i]) / double(rho[i]) * w0, double(m[i]) * w0);
        Eigen::Matrix<double, N, N> M;
        Eigen::Matrix<double, N, 1> e0 = Eigen::Matrix<double, N, 1>::Zero(), q;
        e0(0) = 1;
        for (int r = 0; r < N; ++r) {
            q(r) = a.q[r];
            for (int c = 0; c < N; ++c)
                M(r, c) = a.M[r * N + c];
        }
        const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>> lu(M);
        rcond[i] = lu.rcond();
        out[i] = rcond[i] > kMinRcond ? Real(lu.solve(e0).dot(q)) : rho[i];
    }
};

template <int Dim, class Real>
void ReconstructedDensity::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const std::size_t n = p.size();
    AlignedVector<Real> next(n);
    std::vector<double> rcond(n, 1.0);
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        ReconstructionBody<K, Dim, Real> body{p.data(field::mass), p.data(field::density),
                                              p.data(field::smoothing_length), next.data(), rcond.data()};
        runPairLoop<K>(ctx.hsym, ctx.pairInput(), body);
    });
    for (std::size_t i = 0; i < n; ++i) {
        if (rcond[i] > kMinRcond) continue;
        const auto row = ctx.neighbours.offsets[i + 1] - ctx.neighbours.offsets[i];
        throw InvalidState("reconstructed_density: particle id " + std::to_string(p.ids()[i]) +
                           ": the moment matrix of its " + std::to_string(row) +
                           " neighbours is singular (reciprocal condition number " + std::to_string(rcond[i]) +
                           "); a linear reconstruction in " + std::to_string(Dim) + "-D needs neighbours that span " +
                           "the space around it: raise the smoothing length or use normalised_density");
    }
    std::memcpy(p.data(field::density), next.data(), n * sizeof(Real));
}

template void ReconstructedDensity::run<1, double>(const PassContext<1, double>&) const;
template void ReconstructedDensity::run<2, double>(const PassContext<2, double>&) const;
template void ReconstructedDensity::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
