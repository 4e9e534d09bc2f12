#pragma once
// The float version of the fused continuity + momentum walk of the 3-D dam break (the issue's "report float beside
// it"): the double state converted once, the row kernel of physics/water/continuity_momentum.hpp chosen for float, and
// the OpenMP loop over the first `rows` particles' neighbour-list rows. Shared by BM_DamBreak3D_ContinuityMomentumFloat
// (pass_bench.cpp, every row) and BM_DamBreak3D_ContinuityMomentumFluidFloat (step_bench.cpp, the fluid rows).
#include <array>
#include <cstdint>

#include "physics/common/momentum.hpp"
#include "physics/water/continuity_momentum.hpp"
#include "search/neighbour_list.hpp"

namespace sph::bench {

class FloatContinuityMomentum {
public:
    FloatContinuityMomentum(const FloatContinuityMomentum&) = delete; // a_ points into the arrays
    FloatContinuityMomentum& operator=(const FloatContinuityMomentum&) = delete;
    FloatContinuityMomentum(const Particles<3>& p, const Momentum& momentum) : n_(p.size()) {
        for (int d = 0; d < 3; ++d) {
            x_[d] = toFloat(p.data(field::position, d));
            v_[d] = toFloat(p.data(field::velocity, d));
            acc_[d].assign(n_, 0.0f);
        }
        h_ = toFloat(p.data(field::smoothing_length)), m_ = toFloat(p.data(field::mass));
        rho_ = toFloat(p.data(field::density)), c_ = toFloat(p.data(field::sound_speed));
        q_ = toFloat(p.data(field::pressure));
        for (std::size_t i = 0; i < n_; ++i) // p / rho^2, the symmetric form's factor
            q_[i] = q_[i] / (rho_[i] * rho_[i]);
        drho_.assign(n_, 0.0f);
        for (std::size_t d = 0; d < 3; ++d) {
            a_.x[d] = x_[d].data(), a_.v[d] = v_[d].data(), a_.acc[d] = acc_[d].data();
            a_.g[d] = float(momentum.bodyForce[d]);
        }
        a_.h = h_.data(), a_.m = m_.data(), a_.rho = rho_.data(), a_.c = c_.data(), a_.q = q_.data();
        packed_.assign(8 * n_, 0.0f); // x, v, rho, c of each particle in 32 bytes, as the double pass packs 64
        for (std::size_t i = 0; i < n_; ++i) {
            float* r = packed_.data() + 8 * i;
            for (std::size_t d = 0; d < 3; ++d)
                r[d] = x_[d][i], r[3 + d] = v_[d][i];
            r[6] = rho_[i], r[7] = c_[i];
        }
        a_.packed = packed_.data();
        a_.uniformH = a_.uniformMass = true; // one h, one mass, as in the double run
        a_.drho = drho_.data();
        a_.av = true;
        a_.alpha = float(momentum.artificialViscosity->alpha);
        a_.beta = float(momentum.artificialViscosity->beta);
        a_.eta = float(momentum.artificialViscosity->eta);
        row_ = continuityMomentumRow<3, float>(KernelType::WendlandC2, a_);
    }

    /// @brief One walk over the rows [0, rows) of the (full) neighbour list.
    void run(const NeighbourList& list, std::size_t rows) {
        const std::size_t* offsets = list.offsets.data();
        const std::uint32_t* indices = list.indices.data();
#pragma omp parallel for schedule(dynamic, 256)
        for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(rows); ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            row_(a_, i, indices + offsets[i], offsets[i + 1] - offsets[i]);
        }
    }

    const AlignedVector<float>& densityRate() const {
        return drho_;
    }
    const AlignedVector<float>& acceleration(int d) const {
        return acc_[static_cast<std::size_t>(d)];
    }

private:
    AlignedVector<float> toFloat(const double* x) const {
        AlignedVector<float> f(n_);
        for (std::size_t i = 0; i < n_; ++i)
            f[i] = float(x[i]);
        return f;
    }

    std::size_t n_;
    std::array<AlignedVector<float>, 3> x_, v_, acc_;
    AlignedVector<float> h_, m_, rho_, c_, q_, drho_, packed_;
    ContinuityMomentumArgs<3, float> a_;
    ContinuityMomentumRow<3, float> row_ = nullptr;
};

} // namespace sph::bench
