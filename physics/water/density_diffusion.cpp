#include "physics/water/density_diffusion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "physics/common/real_power.hpp"
#include "physics/describe.hpp"
#include "physics/water/hydrostatic_offset.hpp"

namespace sph {

std::string DensityDiffusion::describe() const {
    if (form == DiffusionForm::Molteni) return "molteni, delta=" + formatNumber(delta) + " c0=" + formatNumber(c0);
    return "fourtakas, delta=" + formatNumber(delta) + " c0=" + formatNumber(c0) + " rho0=" + formatNumber(rho0) +
           " gamma=" + formatNumber(gamma);
}

std::vector<FieldUse> DensityDiffusion::fields() const {
    return {{field::mass, FieldKind::Scalar, false},
            {field::smoothing_length, FieldKind::Scalar, false},
            {field::density, FieldKind::Scalar, false},
            {field::density_rate, FieldKind::Scalar, false},
            rateOf(field::density_rate, FieldKind::Scalar, field::density)};
}

void DensityDiffusion::validate() const {
    if (!(delta >= 0 && std::isfinite(delta)))
        throw InvalidArgument("density_diffusion: delta = " + std::to_string(delta) + " must be >= 0 (0.1 is usual)");
    if (!(c0 > 0 && std::isfinite(c0)))
        throw InvalidArgument("density_diffusion: c0 = " + std::to_string(c0) + " must be > 0");
    if (form == DiffusionForm::Fourtakas && !(rho0 > 0 && gamma >= 1))
        throw InvalidArgument("density_diffusion: the fourtakas form needs the Tait rho0 > 0 and gamma >= 1");
}

template <int Dim, class Real>
void DensityDiffusion::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    struct Body {
        const Real* m;
        const Real* rho;
        Real* rate;
        std::size_t fluid;
        Real scale; // delta c0
        bool hydrostatic;
        Real rho0, rho0OverB;
        RealPower power; // x^gamma
        HydrostaticOffset offset;
        Real g[Dim];
        struct Acc {
            Real sum;
            Real uPerGdx; // u = uPerGdx g . dx (hydrostatic_offset.hpp): rho0 / (B (rho_i / rho0)^gamma), once per row
        };
        Acc begin(std::size_t i) const { return {Real(0), hydrostatic ? rho0OverB / power(rho[i] / rho0) : Real(0)}; }
        void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& geo, Acc& acc) const {
            if (j >= fluid || geo.r2 <= 0) return;
            Real drho = rho[j] - rho[i];
            if (hydrostatic) { // rho^H_j - rho^H_i with p^H_j - p^H_i = rho0 g . (x_j - x_i) = -rho0 g . dx
                Real gdx = 0;
                for (int d = 0; d < Dim; ++d)
                    gdx += g[d] * geo.dx[d];
                // The hydrostatic density at x_j given rho_i at x_i, (rho^H_j / rho0)^gamma = (rho_i / rho0)^gamma
                // + (p^H_j - p^H_i) / B, exact for any depth (Fourtakas's rho0 [(1 + rho0 g z_ij / B)^(1/gamma) - 1]
                // is its value at the surface, rho_i = rho0, and leaves a residual that grows with depth), written
                // rho^H_j - rho_i = rho_i [(1 - u)^(1/gamma) - 1] and summed as a series (hydrostatic_offset.hpp).
                drho -= rho[i] * offset(acc.uPerGdx * gdx);
            }
            Real xg = 0; // (x_j - x_i) . grad_i W = -dx . grad W
            for (int d = 0; d < Dim; ++d)
                xg -= geo.dx[d] * geo.gradW[d];
            acc.sum += 2 * drho * xg / (geo.r2 + Real(0.01) * geo.h * geo.h) * geo.h * m[j] / rho[j];
        }
        void end(std::size_t i, const Acc& acc) const {
            if (i < fluid) rate[i] += scale * acc.sum;
        }
    };
    Body body{p.data(field::mass),
              p.data(field::density),
              p.data(field::density_rate),
              ctx.movingCount(),
              Real(delta * c0),
              form == DiffusionForm::Fourtakas,
              Real(rho0),
              Real(gamma / (c0 * c0)), // rho0 / B with B = c0^2 rho0 / gamma
              RealPower(gamma),
              HydrostaticOffset(1 / gamma),
              {}};
    for (int d = 0; d < Dim; ++d)
        body.g[d] = Real(gravity[static_cast<std::size_t>(d)]);
    runPairPass(ctx, body, Rows::Moving);
}

template void DensityDiffusion::run<1, double>(const PassContext<1, double>&) const;
template void DensityDiffusion::run<2, double>(const PassContext<2, double>&) const;
template void DensityDiffusion::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
