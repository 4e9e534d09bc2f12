#include "physics/common/strain_rate.hpp"

#include "physics/corrections/gradient_correction.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string StrainRate::describe() const {
    return "corrected_gradient=" + describeFlag(correctedGradient);
}

std::vector<FieldUse> StrainRate::fields() const {
    std::vector<FieldUse> f = {{field::mass, FieldKind::Scalar, false},
                               {field::smoothing_length, FieldKind::Scalar, false},
                               {field::velocity, FieldKind::Vector, false},
                               {field::density, FieldKind::Scalar, false},
                               {field::strain_rate, FieldKind::Tensor, true}};
    if (correctedGradient) f.push_back({field::gradient_correction, FieldKind::Tensor, false});
    return f;
}

namespace {

/// The corrected form: accumulate grad v (d_b v^a at [a * Dim + b]), correct each row with L_i, then symmetrise.
template <int Dim, class Real>
struct CorrectedStrainRateBody {
    struct Acc {
        Real g[Dim * Dim];
    };
    const Real* m;
    const Real* rho;
    std::array<const Real*, Dim> v;
    std::array<const Real*, Dim * Dim> L;
    std::array<Real*, Dim * Dim> eps;
    Acc begin(std::size_t) const { return Acc{}; }
    void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
        const Real vol = m[j] / rho[j];
        for (int x = 0; x < Dim; ++x)
            for (int y = 0; y < Dim; ++y)
                a.g[x * Dim + y] += vol * (v[x][j] - v[x][i]) * g.gradW[y];
    }
    void end(std::size_t i, const Acc& a) const {
        Real Li[Dim * Dim], grad[Dim * Dim];
        loadCorrection<Dim>(L, i, Li);
        for (int x = 0; x < Dim; ++x)
            applyCorrection<Dim>(Li, a.g + x * Dim, grad + x * Dim);
        Real div = 0;
        for (int d = 0; d < Dim; ++d)
            div += grad[d * Dim + d];
        for (int x = 0; x < Dim; ++x)
            for (int y = 0; y < Dim; ++y)
                eps[x * Dim + y][i] =
                    grad[y * Dim + x] + grad[x * Dim + y] - (x == y ? Real(2) / Real(3) * div : Real(0));
    }
};

} // namespace

template <int Dim, class Real>
void StrainRate::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    if (correctedGradient) {
        CorrectedStrainRateBody<Dim, Real> body{
            p.data(field::mass), p.data(field::density), std::as_const(p).vector(field::velocity), {}, {}};
        for (int k = 0; k < Dim * Dim; ++k) {
            body.L[k] = std::as_const(p).data(field::gradient_correction, k);
            body.eps[k] = p.data(field::strain_rate, k);
        }
        runPairPass(ctx, body);
        return;
    }
    struct Acc {
        Real e[Dim * Dim];
    };
    struct Body {
        const Real* m;
        const Real* rho;
        std::array<const Real*, Dim> v;
        std::array<Real*, Dim * Dim> eps;
        Acc begin(std::size_t) const { return Acc{}; }
        void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
            const Real vol = m[j] / rho[j];
            Real vji[Dim], div = 0;
            for (int d = 0; d < Dim; ++d) {
                vji[d] = v[d][j] - v[d][i];
                div += vji[d] * g.gradW[d];
            }
            for (int x = 0; x < Dim; ++x)
                for (int y = 0; y < Dim; ++y)
                    a.e[x * Dim + y] += vol * (vji[y] * g.gradW[x] + vji[x] * g.gradW[y] -
                                               (x == y ? Real(2) / Real(3) * div : Real(0)));
        }
        void end(std::size_t i, const Acc& a) const {
            for (int k = 0; k < Dim * Dim; ++k)
                eps[k][i] = a.e[k];
        }
    } body{p.data(field::mass), p.data(field::density), std::as_const(p).vector(field::velocity), {}};
    for (int k = 0; k < Dim * Dim; ++k)
        body.eps[k] = p.data(field::strain_rate, k);
    runPairPass(ctx, body);
}

template void StrainRate::run<1, double>(const PassContext<1, double>&) const;
template void StrainRate::run<2, double>(const PassContext<2, double>&) const;
template void StrainRate::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
