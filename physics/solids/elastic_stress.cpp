#include "physics/solids/elastic_stress.hpp"

#include "physics/corrections/gradient_correction.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string ElasticStress::describe() const {
    return "shear_modulus=" + formatNumber(shearModulus) + " corrected_gradient=" + describeFlag(correctedGradient);
}

std::vector<FieldUse> ElasticStress::fields() const {
    std::vector<FieldUse> f = {{field::mass, FieldKind::Scalar, false},
                               {field::smoothing_length, FieldKind::Scalar, false},
                               {field::density, FieldKind::Scalar, false},
                               {field::velocity, FieldKind::Vector, false},
                               readOrZero(field::deviatoric_stress, FieldKind::Tensor), // unstressed unless set
                               rateOf(field::deviatoric_stress_rate, FieldKind::Tensor, field::deviatoric_stress)};
    if (correctedGradient) f.push_back({field::gradient_correction, FieldKind::Tensor, false});
    return f;
}

template <int Dim, class Real>
void ElasticStress::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const auto& cp = std::as_const(p);
    constexpr int T = Dim * Dim;
    struct Acc {
        Real grad[T]; // d_b v^a at [a * Dim + b], uncorrected: sum_j V_j (v_j - v_i)^a dW/dx^b
    };
    struct Body {
        const Real* m;
        const Real* rho;
        std::array<const Real*, Dim> v;
        std::array<const Real*, T> S;
        std::array<const Real*, T> L;
        std::array<Real*, T> dS;
        Real G;
        bool corrected;
        Acc begin(std::size_t) const { return Acc{}; }
        void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& g, Acc& acc) const {
            const Real vol = m[j] / rho[j];
            for (int a = 0; a < Dim; ++a) {
                const Real dv = vol * (v[a][j] - v[a][i]);
                for (int b = 0; b < Dim; ++b)
                    acc.grad[a * Dim + b] += dv * g.gradW[b];
            }
        }
        void end(std::size_t i, const Acc& acc) const {
            Real grad[T];
            if (corrected) { // (grad v) L^T: each row a is the corrected gradient of v^a, L (sum ...)
                Real Li[T];
                loadCorrection<Dim>(L, i, Li);
                for (int a = 0; a < Dim; ++a)
                    applyCorrection<Dim>(Li, acc.grad + a * Dim, grad + a * Dim);
            } else {
                for (int k = 0; k < T; ++k)
                    grad[k] = acc.grad[k];
            }
            Real trace = 0;
            for (int d = 0; d < Dim; ++d)
                trace += grad[d * Dim + d];
            Real Si[T];
            for (int k = 0; k < T; ++k)
                Si[k] = S[k][i];
            for (int a = 0; a < Dim; ++a)
                for (int b = 0; b < Dim; ++b) {
                    const Real edot = Real(0.5) * (grad[a * Dim + b] + grad[b * Dim + a]);
                    Real rate = 2 * G * (edot - (a == b ? trace / 3 : Real(0)));
                    for (int c = 0; c < Dim; ++c) {
                        const Real omegaBC = Real(0.5) * (grad[b * Dim + c] - grad[c * Dim + b]);
                        const Real omegaAC = Real(0.5) * (grad[a * Dim + c] - grad[c * Dim + a]);
                        rate += Si[a * Dim + c] * omegaBC + omegaAC * Si[c * Dim + b];
                    }
                    dS[a * Dim + b][i] = rate;
                }
        }
    } body{cp.data(field::mass), cp.data(field::density), cp.vector(field::velocity), {}, {}, {},
           Real(shearModulus),   correctedGradient};
    for (int k = 0; k < T; ++k) {
        body.S[k] = cp.data(field::deviatoric_stress, k);
        body.dS[k] = p.data(field::deviatoric_stress_rate, k);
        if (correctedGradient) body.L[k] = cp.data(field::gradient_correction, k);
    }
    runPairPass(ctx, body);
}

template void ElasticStress::run<1, double>(const PassContext<1, double>&) const;
template void ElasticStress::run<2, double>(const PassContext<2, double>&) const;
template void ElasticStress::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
