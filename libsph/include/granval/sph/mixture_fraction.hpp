#pragma once
// Volume fractions of the two-fluid mixture of Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307 (the
// phi_s, phi_l = 1 - phi_s of the interaction force, Eqs. 13-14; docs/models.md sec. 5,
// two_fluid_solver.hpp): the solid fraction a water particle i sees is the SPH interpolation of the soil's,
//     phi_s(x_i) = (sum_k V_k phi_k W_ik + sum_w V_w phi_w W_iw) / (sum_j V_j W_ij + sum_w V_w W_iw),
// k soil, j water, w tank walls, with the walls carrying the Shepard average of the soil next to them,
//     phi_w = sum_k V_k phi_k W_wk / sum_k V_k W_wk,
// so that the floor does not truncate the sum; the denominator (the kernel sum of the mixture volumes that
// water and walls tile) makes the interior of the column exact for any kernel. Acts on: water particles
// (phi_l) and tank walls (phi_w); from: soil, water and walls. Per particle, so the callers' loops run in
// parallel with any schedule.
#include "granval/sph/neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace granval::sph {

/// One source set of the interpolation: positions, a per-particle factor (its meaning given by the caller)
/// and the cell list.
template <class Real>
struct FractionSource {
    const Real *x, *y, *factor;
    const CellList<2, Real>* cells;
};

/// sum_k W(|pos - x_k|) factor_k over one source. Candidates beyond the support (two thirds of them) are
/// skipped before the kernel: W is 0 there.
template <class Real, class Kernel>
[[nodiscard]] Real kernel_sum(const Kernel& kernel, const Vec<2, Real>& pos,
                              const FractionSource<Real>& src) {
    const Real support2 = kernel.support() * kernel.support();
    Real sum = 0;
    src.cells->for_each_range(pos, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            const Real dx = pos[0] - src.x[k], dy = pos[1] - src.y[k];
            const Real r2 = dx * dx + dy * dy;
            if (r2 < support2) sum += kernel.W(std::sqrt(r2)) * src.factor[k];
        }
    });
    return sum;
}

/// phi_w at (xw, yw): soil factor = V_k, solid = V_k phi_k (0 where no soil is within the support).
template <class Real, class Kernel>
[[nodiscard]] Real wall_solid_fraction(const Kernel& kernel, Real xw, Real yw,
                                       const FractionSource<Real>& soil, const Real* solid) {
    Real sw = 0, sp = 0;
    soil.cells->for_each_range({{xw, yw}}, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            const Real dx = xw - soil.x[k], dy = yw - soil.y[k];
            const Real wk = kernel.W(std::sqrt(dx * dx + dy * dy));
            sw += wk * soil.factor[k];
            sp += wk * solid[k];
        }
    });
    return sw > Real(0) ? sp / sw : Real(0);
}

/// phi_l = 1 - phi_s(x_i) at (xi, yi), clamped to [floor, 1]: soil factor V_k phi_k, water factor V_j,
/// wall factor phi_w (walls of uniform volume wall_volume). 1 where no soil is within the support (most of
/// the tank), without the normalising sums.
template <class Real, class Kernel>
[[nodiscard]] Real fluid_fraction_at(const Kernel& kernel, Real xi, Real yi, const FractionSource<Real>& soil,
                                     const FractionSource<Real>& water, const FractionSource<Real>& walls,
                                     Real wall_volume, Real floor) {
    const Vec<2, Real> pos{{xi, yi}};
    const Real support2 = kernel.support() * kernel.support();
    Real phis = kernel_sum(kernel, pos, soil);
    if (!(phis > Real(0))) return Real(1);
    Real norm = kernel_sum(kernel, pos, water);
    walls.cells->for_each_range(pos, [&](std::size_t b, std::size_t e) {
        for (std::size_t w = b; w < e; ++w) {
            const Real dx = xi - walls.x[w], dy = yi - walls.y[w];
            const Real r2 = dx * dx + dy * dy;
            if (r2 >= support2) continue;
            const Real wv = kernel.W(std::sqrt(r2)) * wall_volume;
            phis += wv * walls.factor[w];
            norm += wv;
        }
    });
    return std::clamp(Real(1) - phis / norm, floor, Real(1));
}

} // namespace granval::sph
