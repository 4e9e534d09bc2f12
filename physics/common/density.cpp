#include "physics/common/density.hpp"

#include <cstring>

#include "core/parallel.hpp"
#include "core/simd_isa.hpp"
#include "physics/common/force_bodies.hpp"
#include "physics/common/pair_lanes.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string SummationDensity::describe() const {
    return "";
}

std::vector<FieldUse> SummationDensity::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void SummationDensity::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const Real* __restrict m = p.data(field::mass);
    const Real* __restrict h = p.data(field::smoothing_length);
    Real* __restrict rho = p.data(field::density);
    if (ctx.hsym != HSymmetrisation::AveragedKernel && !scalarPairLoops()) { // on SIMD lanes: the same bits
        SummationLaneArgs<Dim, Real> args;
        args.in = laneInput(ctx, Rows::All);
        args.m = m;
        args.rho = rho;
        runLaneBlocks(args, summationBlock<Dim, Real>(ctx.kernel));
        return;
    }
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        struct Body {
            const Real* m;
            const Real* h;
            Real* rho;
            Real begin(std::size_t) const { return Real(0); }
            void pair(std::size_t, std::size_t j, const PairGeometry<Dim, Real>& g, Real& acc) const {
                acc += m[j] * g.w;
            }
            void end(std::size_t i, Real acc) const { rho[i] = acc + m[i] * K::W(Real(0), h[i]); }
        } body{m, h, rho};
        runPairLoop<K>(ctx.hsym, ctx.pairInput(), body);
    });
}

std::string NormalisedDensity::describe() const {
    return "";
}

std::vector<FieldUse> NormalisedDensity::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void NormalisedDensity::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const Real* __restrict m = p.data(field::mass);
    const Real* __restrict h = p.data(field::smoothing_length);
    Real* rhoField = p.data(field::density);
    // The denominator reads the previous densities of the neighbours: write into a copy, then swap in.
    AlignedVector<Real> next(p.size());
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using K = decltype(kernel);
        struct Acc {
            Real num, den;
        };
        struct Body {
            const Real* m;
            const Real* h;
            const Real* rho;
            Real* out;
            Acc begin(std::size_t) const { return {Real(0), Real(0)}; }
            void pair(std::size_t, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& a) const {
                a.num += m[j] * g.w;
                a.den += m[j] / rho[j] * g.w;
            }
            void end(std::size_t i, const Acc& a) const {
                const Real w0 = K::W(Real(0), h[i]);
                out[i] = (a.num + m[i] * w0) / (a.den + m[i] / rho[i] * w0);
            }
        } body{m, h, rhoField, next.data()};
        runPairLoop<K>(ctx.hsym, ctx.pairInput(), body);
    });
    std::memcpy(rhoField, next.data(), p.size() * sizeof(Real));
}

std::string ContinuityDensity::describe() const {
    return form == ContinuityForm::Mass ? "form=mass" : "form=rho_weighted";
}

std::vector<FieldUse> ContinuityDensity::fields() const {
    std::vector<FieldUse> f = {{field::mass, FieldKind::Scalar, false},
                               {field::smoothing_length, FieldKind::Scalar, false},
                               {field::velocity, FieldKind::Vector, false},
                               rateOf(field::density_rate, FieldKind::Scalar, field::density)};
    // The mass form, sum_j m_j v_ij . grad W_ij, reads no density (so a wall pass that sets the walls' density commutes
    // with it); the rho-weighted one does.
    if (form == ContinuityForm::RhoWeighted) f.push_back({field::density, FieldKind::Scalar, false});
    return f;
}

template <int Dim, class Real>
void ContinuityDensity::run(const PassContext<Dim, Real>& ctx) const {
    auto body = makeContinuityBody(*this, ctx.particles);
    runPairPass(ctx, body, Rows::Moving); // a fixed particle's density is not integrated
}

#define SPH_DENSITY_INSTANTIATE(DIM)                                                                                   \
    template void SummationDensity::run<DIM, double>(const PassContext<DIM, double>&) const;                           \
    template void NormalisedDensity::run<DIM, double>(const PassContext<DIM, double>&) const;                          \
    template void ContinuityDensity::run<DIM, double>(const PassContext<DIM, double>&) const
SPH_DENSITY_INSTANTIATE(1);
SPH_DENSITY_INSTANTIATE(2);
SPH_DENSITY_INSTANTIATE(3);

} // namespace sph
