#pragma once
// Volume fractions of the two-fluid mixture of Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307 (the
// phi_s, phi_l = 1 - phi_s of the interaction force, Eqs. 13-14; docs/models.md sec. 5,
// two_fluid_solver.hpp). The solid fraction a water particle i sees is the soil's, interpolated and
// normalised by the soil's own kernel sum (its coverage of the point):
//     phi_s(x_i) = (sum_k V_k phi_k W_ik + V_w sum_w phi_w W_iw) / max(D_i, c S0),
//     D_i = sum_k V_k W_ik + V_w sum_w chi_w W_iw,
// k soil, w tank walls, S0 the kernel sum of the full initial lattice (dx^2 sum W, ~1), c = 0.8
// (kFullCoverage). Where the soil covers the point (D_i >= c S0: the column's interior and its walls) this
// is the Shepard average of the grains' phi_k, which a water particle's position relative to the soil
// particles does not change; across the column's surface it falls with the coverage D_i / (c S0) to 0 as the
// last soil particle leaves the support. The walls carry the soil's coverage of the mixture volume next to
// them and its packing there,
//     chi_w = min(1, D_w / S_w),  phi_w = chi_w A_w / D_w = A_w / max(D_w, S_w),
//     A_w = sum_k V_k phi_k W_wk,  D_w = sum_k V_k W_wk,  S_w = sum_j dx^2 W(|x_w - x_j^0|),
// S_w the mixture volume next to wall particle w, summed over the initial water lattice x_j^0 (which tiles
// the tank's mixture), so that the floor does not truncate the sums; both are continuous as soil comes and
// goes (the plain Shepard average of the soil at the walls jumped from phi_k to 0 when the last soil particle
// left, moving the phi_l of the water beside that wall by up to 0.07 in one step).
//
// Why the soil's sum and not the water's (sum_j V_j W_ij, an earlier denominator): the water's own
// particle sits in that sum at W(0) wherever it is, while its soil partner (the lattices coincide at the
// start) moves away from it, so phi_s fell as the square of a water particle's offset from the soil,
// 0.47 phi_s (delta / h)^2 for the cubic spline at h = 1.2 dx; with a uniform offset of the lattices the
// lattice sums' ripple, ~1e-3 at a quarter of dx, remained. With stiff water phi_l becomes pressure at
// rho~ c0^2 / phi_l: 0.1 dx of offset lowered the pressure of a water particle by ~80 kPa at c0 = 133 m/s, a
// potential that pushed pore water away from its soil; the water particle in the column's corner at the
// floor ran into the corner and the noise spread from there. Acts on:
// water particles (phi_l) and tank walls (phi_w, chi_w); from: soil and walls. Per particle, so the callers'
// loops run in parallel with any schedule.
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/pair_blocks.hpp"

#include <algorithm>
#include <cmath>

namespace granval::sph {

/// The soil's coverage D_i / S0 at or above which phi_s is the Shepard average of the soil (header comment).
inline constexpr double kFullCoverage = 0.8;

/// One source set of the interpolation: positions, one or two per-particle factors (their meaning given by
/// the caller; factor2 may be null), the set's size and its cell list.
template <class Real>
struct FractionSource {
    const Real *x, *y, *factor, *factor2;
    std::size_t size;
    const CellList<2, Real>* cells;
};

/// The two kernel sums of a point: sum W factor, sum W factor2.
template <class Real>
struct KernelSums {
    Real a = 0, b = 0;
};

namespace detail {
/// One lane block (pair_blocks.hpp) of sum_k W_k a_k and, with Two, sum_k W_k b_k; the arrays start at the
/// block's first candidate. W is 0 beyond the support (the clamp of the kernel).
template <bool Two, class Real, class Evaluator, class Lanes>
inline void kernel_sum_block(const Evaluator kernel_at, Real xi, Real yi, Lanes lanes, const Real* sx,
                             const Real* sy, const Real* a, const Real* b, int first, int last, Real* acc_a,
                             Real* acc_b) {
#pragma omp simd
    for (int l = 0; l < decltype(lanes)::value; ++l) {
        const Real dx = xi - sx[l], dy = yi - sy[l];
        const Real wk = kernel_at.W(std::sqrt(dx * dx + dy * dy));
        const Real w = l >= first && l < last ? wk : Real(0);
        acc_a[l] += w * a[l];
        if constexpr (Two) acc_b[l] += w * b[l];
    }
}

/// sum_k W(|x_i - x_k|) factor_k and (where the source has it) sum_k W factor2_k over one source.
template <class Real, class Evaluator>
inline KernelSums<Real> kernel_sums(const Evaluator& kernel_at, Real xi, Real yi,
                                    const FractionSource<Real>& src) {
    constexpr std::size_t W = kPairLanes<Real>;
    alignas(64) Real acc_a[W] = {};
    alignas(64) Real acc_b[W] = {};
    src.cells->for_each_range({{xi, yi}}, [&](std::size_t begin, std::size_t end) {
        for_each_block<Real>(begin, end, src.size, [&](auto lanes, std::size_t start, int first, int last) {
            const Real *const sx = src.x + start, *const sy = src.y + start, *const a = src.factor + start;
            if (src.factor2)
                kernel_sum_block<true>(kernel_at, xi, yi, lanes, sx, sy, a, src.factor2 + start, first, last,
                                       acc_a, acc_b);
            else
                kernel_sum_block<false>(kernel_at, xi, yi, lanes, sx, sy, a, a, first, last, acc_a, acc_b);
        });
    });
    KernelSums<Real> out;
    for (std::size_t l = 0; l < W; ++l) {
        out.a += acc_a[l];
        out.b += acc_b[l];
    }
    return out;
}
} // namespace detail

/// S_w at (xw, yw) (header comment): the kernel sum of the initial water lattice, factor dx^2.
/// kernel_at: the kernel's evaluator() (kernels.hpp).
template <class Real, class Evaluator>
[[nodiscard]] Real wall_mixture_volume(const Evaluator& kernel_at, Real xw, Real yw,
                                       const FractionSource<Real>& lattice) {
    return detail::kernel_sums(kernel_at, xw, yw, lattice).a;
}

/// What the soil lends wall particle w: phi_w and the coverage chi_w (header comment).
template <class Real>
struct WallFraction {
    Real solid = 0, coverage = 0;
};

/// phi_w and chi_w at (xw, yw) (header comment): soil factors V_k phi_k and V_k, mixture_volume = S_w; 0
/// where no soil is within the support or S_w = 0 (no water lattice near: a wall the mixture never touches).
template <class Real, class Evaluator>
[[nodiscard]] WallFraction<Real> wall_solid_fraction(const Evaluator& kernel_at, Real xw, Real yw,
                                                     const FractionSource<Real>& soil, Real mixture_volume) {
    const auto [solid, volume] = detail::kernel_sums(kernel_at, xw, yw, soil);
    if (!(solid > Real(0)) || !(volume > Real(0)) || !(mixture_volume > Real(0))) return {};
    return {solid / std::max(volume, mixture_volume), std::min(volume / mixture_volume, Real(1))};
}

/// phi_l = 1 - phi_s(x_i) at (xi, yi), clamped to [floor, 1] (header comment): soil factors V_k phi_k and
/// V_k, wall factors phi_w and chi_w (walls of uniform volume wall_volume), full_sum = S0. 1 where no soil is
/// within the support (most of the tank), without the wall sums.
template <class Real, class Evaluator>
[[nodiscard]] Real fluid_fraction_at(const Evaluator& kernel_at, Real xi, Real yi,
                                     const FractionSource<Real>& soil, const FractionSource<Real>& walls,
                                     Real wall_volume, Real full_sum, Real floor) {
    auto [solid, covered] = detail::kernel_sums(kernel_at, xi, yi, soil);
    if (!(solid > Real(0))) return Real(1);
    const auto wall = detail::kernel_sums(kernel_at, xi, yi, walls);
    solid += wall_volume * wall.a;
    covered += wall_volume * wall.b;
    const Real phis = solid / std::max(covered, static_cast<Real>(kFullCoverage) * full_sum);
    return std::clamp(Real(1) - phis, floor, Real(1));
}

/// S0: the kernel sum dx^2 sum W(|x_j|) over a full square lattice of spacing dx with a particle at the
/// origin.
template <class Kernel>
[[nodiscard]] double full_lattice_sum(const Kernel& kernel, double dx) {
    const int reach = static_cast<int>(std::ceil(static_cast<double>(kernel.support()) / dx)) + 1;
    double sum = 0.0;
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b)
            sum += static_cast<double>(kernel.W(
                static_cast<decltype(kernel.h)>(dx * std::sqrt(static_cast<double>(a * a + b * b)))));
    return sum * dx * dx;
}

} // namespace granval::sph
