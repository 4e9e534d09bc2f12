#include "physics/corrections/xsph.hpp"

#include "physics/describe.hpp"

namespace sph {

std::string Xsph::describe() const {
    return "epsilon=" + formatNumber(epsilon);
}

std::vector<FieldUse> Xsph::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, false},
            {field::velocity, FieldKind::Vector, false},
            rateOf(field::xsph_correction, FieldKind::Vector, field::position, RateRole::Drift)};
}

template <int Dim, class Real>
void Xsph::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    struct Acc {
        Real dv[Dim];
    };
    struct Body {
        const Real* m;
        const Real* rho;
        std::array<const Real*, Dim> v;
        std::array<Real*, Dim> out;
        Real eps;
        Acc begin(std::size_t) const { return Acc{}; }
        void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
            const Real f = 2 * m[j] / (rho[i] + rho[j]) * g.w;
            for (int d = 0; d < Dim; ++d)
                a.dv[d] += f * (v[d][j] - v[d][i]);
        }
        void end(std::size_t i, const Acc& a) const {
            for (int d = 0; d < Dim; ++d)
                out[d][i] = eps * a.dv[d];
        }
    } body{p.data(field::mass), p.data(field::density), std::as_const(p).vector(field::velocity),
           p.vector(field::xsph_correction), Real(epsilon)};
    runPairPass(ctx, body);
}

template void Xsph::run<1, double>(const PassContext<1, double>&) const;
template void Xsph::run<2, double>(const PassContext<2, double>&) const;
template void Xsph::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
