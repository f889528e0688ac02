#pragma once
// Volume fractions of the two-fluid mixture of Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307 (the
// phi_s, phi_l = 1 - phi_s of the interaction force, Eqs. 13-14; docs/models.md sec. 5,
// two_fluid_solver.hpp): the solid fraction a water particle i sees is the SPH interpolation of the soil's,
//     phi_s(x_i) = (sum_k V_k phi_k W_ik + sum_w V_w phi_w W_iw) / (sum_j V_j W_ij + sum_w V_w W_iw),
// k soil, j water, w tank walls, with the walls carrying the solid fraction of the mixture next to them,
//     phi_w = min(1, sum_k V_k phi_k W_wk / S_w),   S_w = sum_j dx^2 W(|x_w - x_j^0|),
// S_w the mixture volume next to wall particle w, summed over the initial water lattice x_j^0 (which tiles
// the tank's mixture), so that the floor does not truncate the sum; the denominator of phi_s (the kernel sum
// of the mixture volumes that water and walls tile) makes the interior of the column exact for any kernel.
// Under the column phi_w is the soil's phi. It is continuous as soil comes and goes: the Shepard average of
// the soil, sum_k V_k phi_k W_wk / sum_k V_k W_wk (until session 8), jumps from phi_k to 0 when the last soil
// particle leaves a wall particle's support (at the side walls above a settling column, along the floor
// ahead of the front), and each jump moved the phi_l of the water beside that wall by up to 0.07 in one step:
// a pressure shock of 1e5 Pa in stiff water. S_w comes from the lattice, not the moving water: summed over
// the water's current positions, phi_w fed back on the water next to the walls and drove the corner
// particle into the floor (docs/validation.md, "Session 8"). Acts on: water particles
// (phi_l) and tank walls (phi_w); from: soil, water and walls. Per particle, so the callers' loops run in
// parallel with any schedule.
#include "granval/sph/neighbours.hpp"
#include "granval/sph/pair_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace granval::sph {

/// One source set of the interpolation: positions, a per-particle factor (its meaning given by the caller),
/// the set's size and its cell list.
template <class Real>
struct FractionSource {
    const Real *x, *y, *factor;
    std::size_t size;
    const CellList<2, Real>* cells;
};

namespace detail {
/// One lane block (pair_blocks.hpp) of sum_k W_k a_k and, with Weights, sum_k W_k; the arrays start at the
/// block's first candidate. W is 0 beyond the support (the clamp of the kernel).
template <bool Weights, class Real, class Evaluator, class Lanes>
inline void kernel_sum_block(const Evaluator kernel_at, Real xi, Real yi, Lanes lanes, const Real* sx,
                             const Real* sy, const Real* a, int first, int last, Real* acc_a, Real* acc_w) {
#pragma omp simd
    for (int l = 0; l < decltype(lanes)::value; ++l) {
        const Real dx = xi - sx[l], dy = yi - sy[l];
        const Real wk = kernel_at.W(std::sqrt(dx * dx + dy * dy));
        const Real w = l >= first && l < last ? wk : Real(0);
        acc_a[l] += w * a[l];
        if constexpr (Weights) acc_w[l] += w;
    }
}

/// sum_k W(|x_i - x_k|) factor_k over one source, and sum_k W into *weight_sum when it is given.
template <class Real, class Evaluator>
inline Real kernel_sums(const Evaluator& kernel_at, Real xi, Real yi, const FractionSource<Real>& src,
                        std::type_identity_t<Real*> weight_sum = nullptr) {
    constexpr std::size_t W = kPairLanes<Real>;
    alignas(64) Real acc_a[W] = {};
    alignas(64) Real acc_w[W] = {};
    src.cells->for_each_range({{xi, yi}}, [&](std::size_t begin, std::size_t end) {
        for_each_block<Real>(begin, end, src.size, [&](auto lanes, std::size_t start, int first, int last) {
            const Real *const sx = src.x + start, *const sy = src.y + start, *const a = src.factor + start;
            if (weight_sum)
                kernel_sum_block<true>(kernel_at, xi, yi, lanes, sx, sy, a, first, last, acc_a, acc_w);
            else
                kernel_sum_block<false>(kernel_at, xi, yi, lanes, sx, sy, a, first, last, acc_a, acc_w);
        });
    });
    Real sa = 0, sw = 0;
    for (std::size_t l = 0; l < W; ++l) {
        sa += acc_a[l];
        sw += acc_w[l];
    }
    if (weight_sum) *weight_sum = sw;
    return sa;
}
} // namespace detail

/// S_w at (xw, yw) (header comment): the kernel sum of the initial water lattice, factor dx^2.
/// kernel_at: the kernel's evaluator() (kernels.hpp).
template <class Real, class Evaluator>
[[nodiscard]] Real wall_mixture_volume(const Evaluator& kernel_at, Real xw, Real yw,
                                       const FractionSource<Real>& lattice) {
    return detail::kernel_sums(kernel_at, xw, yw, lattice);
}

/// phi_w at (xw, yw) (header comment): soil factor V_k phi_k, mixture_volume = S_w; 0 where no soil is
/// within the support or S_w = 0 (no water lattice near: a wall the mixture never touches).
template <class Real, class Evaluator>
[[nodiscard]] Real wall_solid_fraction(const Evaluator& kernel_at, Real xw, Real yw,
                                       const FractionSource<Real>& soil, Real mixture_volume) {
    const Real solid = detail::kernel_sums(kernel_at, xw, yw, soil);
    if (!(solid > Real(0)) || !(mixture_volume > Real(0))) return Real(0);
    return std::min(solid / mixture_volume, Real(1));
}

/// phi_l = 1 - phi_s(x_i) at (xi, yi), clamped to [floor, 1]: soil factor V_k phi_k, water factor V_j,
/// wall factor phi_w (walls of uniform volume wall_volume). 1 where no soil is within the support (most of
/// the tank), without the normalising sums.
template <class Real, class Evaluator>
[[nodiscard]] Real fluid_fraction_at(const Evaluator& kernel_at, Real xi, Real yi,
                                     const FractionSource<Real>& soil, const FractionSource<Real>& water,
                                     const FractionSource<Real>& walls, Real wall_volume, Real floor) {
    Real phis = detail::kernel_sums(kernel_at, xi, yi, soil);
    if (!(phis > Real(0))) return Real(1);
    Real norm = detail::kernel_sums(kernel_at, xi, yi, water);
    Real wall_w = 0;
    phis += wall_volume * detail::kernel_sums(kernel_at, xi, yi, walls, &wall_w);
    norm += wall_volume * wall_w;
    return std::clamp(Real(1) - phis / norm, floor, Real(1));
}

} // namespace granval::sph
