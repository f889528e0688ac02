#pragma once
// The Darcy part of the interaction force of Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307, Eq. (13),
// f_s = ... + C_d (v_l - v_s), f_l = -f_s, with C_d of Eq. (14), as a pairwise exactly relaxed exchange
// between soil particles k and water particles j over one step dt (two_fluid_solver.hpp, docs/models.md):
//     J_kj = V_k V_j W_kj m*_kj (1 - exp(-dt/tau_kj)) (v_j - v_k),   m* = 1 / (1/rho_k + 1/rho_j),
//     dt/tau_kj = dt C_d (1/rho_k + 1/rho_j),   C_d = phi_l^2 rho~_j g / k,
// phi_l the porosity of the pack at the grains, 1 - rho_k / rho~_s (fluid.drag_porosity = grains, the
// default), or the water particle's fraction phi_l,j (= water, the authors' code); they differ at the
// column's surface (rho partial densities, rho~ intrinsic; models/darcy_drag.hpp). Acts on: soil particles
// (+J_kj) and water particles (-J_kj); from: each other. Jacobi over the pairs: every impulse from the
// velocities before the step, each computed once and applied to both particles, so momentum is conserved to
// round-off and no velocity leaves the interval spanned before the step.
//
// Parallel and deterministic for any thread count: the soil is sorted by cell row, and bands of 2 reach
// rows (a contiguous range of soil particles each) are coloured even and odd. The water candidates of a
// band lie in its rows and `reach` rows either side, so two bands of one colour never share a water
// particle: the bands of a colour run in parallel, each band serially in index order, and every water
// particle receives its impulses in the same order (even band first, then odd; within a band by soil
// index) whatever the number of threads.
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/models/darcy_drag.hpp"
#include "granval/sph/operators/wcsph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace granval::sph {

/// Per-step work arrays of exchange_pairwise_drag (kept between steps to avoid reallocating).
template <class Real>
struct PairwiseDragScratch {
    std::array<std::vector<Real>, 2> water_dv; ///< momentum received by each water particle (per volume)
    std::vector<Real> water_inv_rho;           ///< 1 / rho_j
    std::vector<Real> water_porosity2;         ///< phi_l,j^2 (fluid.drag_porosity = water only)
};

namespace detail {

/// The soil particle of one row of drag pairs.
template <class Real>
struct DragSoilParticle {
    Real x, y, vx, vy;
    Real inv_rho; ///< 1 / rho_k
    Real volume;  ///< V_k
    Real rate;    ///< dt g phi_l,k^2 / k (grains), so that dt / tau_kj = rate rho~_j (1/rho_k + 1/rho_j);
                  ///< dt g / k (water), the pair then multiplying by phi_l,j^2 (DragWaterArrays::porosity2)
};

/// The water arrays the pairs read.
template <class Real>
struct DragWaterArrays {
    const Real *x, *y, *vx, *vy, *inv_rho, *volume, *intrinsic_density;
    const Real* porosity2; ///< phi_l,j^2 (fluid.drag_porosity = water); nullptr (grains)
};

/// The pairs of soil particle k with the water candidates of one block (for_each_block in wcsph.hpp: lane l
/// is candidate start + l, active for first <= l < last): adds -J_kj to dv of each active j and J_kj to lane
/// l of acc. Series: every dt/tau_kj is known to be <= kRelaxedSeriesBound, so the relaxed fraction is the
/// library-free series and the block vectorises; otherwise relaxed_fraction() per pair. Inactive lanes
/// neither read nor write dv: they may belong to another band's water. WaterPorosity: C_d takes the water
/// particle's phi_l,j^2 (w.porosity2), the soil particle's porosity being left out of k.rate.
template <bool Series, bool WaterPorosity, class Real, class Evaluator, class Lanes>
inline void drag_block(const Evaluator kernel_at, const DragSoilParticle<Real> k,
                       const DragWaterArrays<Real> w, Lanes lanes, std::size_t start, int first, int last,
                       Real* dvx, Real* dvy, Real* acc_x, Real* acc_y) {
    const Real *const wx = w.x + start, *const wy = w.y + start, *const wvx = w.vx + start,
                      *const wvy = w.vy + start;
    const Real *const winv = w.inv_rho + start, *const wvol = w.volume + start,
                      *const wrt = w.intrinsic_density + start;
    [[maybe_unused]] const Real* const wq = WaterPorosity ? w.porosity2 + start : nullptr;
    Real *const dx_out = dvx + start, *const dy_out = dvy + start;
    // check-vectorised: the Series = false instantiation stays scalar (relaxed_fraction() calls libm's expm1)
#pragma omp simd
    for (int l = 0; l < decltype(lanes)::value; ++l) {
        const Real dx = k.x - wx[l], dy = k.y - wy[l];
        const Real weight = k.volume * wvol[l] * kernel_at.W(std::sqrt(dx * dx + dy * dy));
        const Real S = k.inv_rho + winv[l]; // 1 / m*
        Real x = k.rate * wrt[l] * S;       // dt / tau_kj
        if constexpr (WaterPorosity) x *= wq[l];
        const Real f = Series ? relaxed_fraction_series(x) : relaxed_fraction(x);
        const bool pair = l >= first && l < last && weight > Real(0);
        const Real c = pair ? weight * f / S : Real(0);
        const Real jx = c * (wvx[l] - k.vx), jy = c * (wvy[l] - k.vy);
        acc_x[l] += jx;
        acc_y[l] += jy;
        if (pair) {
            dx_out[l] -= jx;
            dy_out[l] -= jy;
        }
    }
}

} // namespace detail

/// Darcy drag over dt between the soil and the water (header comment); updates both sets' velocities.
/// soil_volume: V_k = m_k / rho_k; water_volume: V_j; water_intrinsic_density: rho~_j. The cell lists must
/// be those of the current positions (the bands are the soil's cell rows).
template <class Real, class Kernel>
void exchange_pairwise_drag(const Kernel& kernel, const DarcyDrag<Real>& drag, Real grain_density,
                            Real gravity, Real dt, ParticleSet<2, Real>& soil, const Real* soil_volume,
                            const CellList<2, Real>& soil_cells, ParticleSet<2, Real>& water,
                            const Real* water_volume, const Real* water_intrinsic_density,
                            const CellList<2, Real>& water_cells, PairwiseDragScratch<Real>& scratch,
                            const Real* water_fraction = nullptr) {
    constexpr std::size_t W = detail::kPairLanes<Real>;
    const std::size_t ns = soil.size(), n = water.size();
    if (ns == 0 || n == 0) return;
    const CellGrid<2, Real>& grid = soil_cells.grid();
    const std::int64_t rows = grid.extent(1), reach = grid.reach();
    const std::int64_t band_rows = 2 * reach;
    const std::int64_t bands = (rows + band_rows - 1) / band_rows;
    // The water that any pair can reach: the soil's rows and `reach` rows either side.
    const std::int64_t first_row = grid.coord(1, soil.x[1][0]), last_row = grid.coord(1, soil.x[1][ns - 1]);
    const std::size_t wb = water_cells.row_begin(std::max<std::int64_t>(first_row - reach, 0));
    const std::size_t we = water_cells.row_begin(std::min<std::int64_t>(last_row + reach + 1, rows));
    for (auto& dv : scratch.water_dv)
        dv.resize(n);
    scratch.water_inv_rho.resize(n);
    const bool grains = water_fraction == nullptr; // the porosity is the soil particle's
    if (!grains) scratch.water_porosity2.resize(n);
    Real* const dvx = scratch.water_dv[0].data();
    Real* const dvy = scratch.water_dv[1].data();
    Real* const inv_rho = scratch.water_inv_rho.data();
    Real* const q = grains ? nullptr : scratch.water_porosity2.data();
    const detail::DragWaterArrays<Real> warr{
        water.x[0].data(), water.x[1].data(), water.v[0].data(),       water.v[1].data(),
        inv_rho,           water_volume,      water_intrinsic_density, q};
    // Bounds of (phi_l,j^2) rho~_j and 1/rho_j over the reachable water, for the per-particle bound of
    // dt/tau_kj.
    Real max_intrinsic = 0, max_inv_rho = 0;
    const auto kernel_at = kernel.evaluator();                                        // once, not per block
    const Real rate_per_porosity2 = dt * drag.coefficient(Real(1), Real(1), gravity); // dt g / k
#pragma omp parallel if (ns > kSoilParallelThreshold)
    {
#pragma omp for schedule(static) reduction(max : max_intrinsic, max_inv_rho)
        for (std::size_t j = wb; j < we; ++j) {
            dvx[j] = 0;
            dvy[j] = 0;
            inv_rho[j] = Real(1) / water.rho[j];
            Real intrinsic = water_intrinsic_density[j];
            if (!grains) {
                q[j] = water_fraction[j] * water_fraction[j];
                intrinsic *= q[j];
            }
            max_intrinsic = std::max(max_intrinsic, intrinsic);
            max_inv_rho = std::max(max_inv_rho, inv_rho[j]);
        }
        for (std::int64_t colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(dynamic, 1)
            for (std::int64_t band = colour; band < bands; band += 2) {
                const std::size_t kb = soil_cells.row_begin(band * band_rows);
                const std::size_t ke = soil_cells.row_begin(std::min(band * band_rows + band_rows, rows));
                for (std::size_t k = kb; k < ke; ++k) {
                    // Eq. (14) by default with the porosity of the pack where the grains are (the soil
                    // particle's packing): a grain at the column's surface drags the clear water next to it
                    // as a grain of the pack, not with the phi_l = 1 of that water (the authors' choice).
                    const Real porosity = grains ? Real(1) - soil.rho[k] / grain_density : Real(1);
                    const detail::DragSoilParticle<Real> sk{soil.x[0][k],
                                                            soil.x[1][k],
                                                            soil.v[0][k],
                                                            soil.v[1][k],
                                                            Real(1) / soil.rho[k],
                                                            soil_volume[k],
                                                            rate_per_porosity2 * porosity * porosity};
                    const bool series =
                        sk.rate * max_intrinsic * (sk.inv_rho + max_inv_rho) <= kRelaxedSeriesBound<Real>;
                    alignas(64) Real acc_x[W] = {};
                    alignas(64) Real acc_y[W] = {};
                    water_cells.for_each_range({{sk.x, sk.y}}, [&](std::size_t b, std::size_t e) {
                        detail::for_each_block<Real>(
                            b, e, n, [&](auto lanes, std::size_t start, int first, int last) {
                                auto pairs = [&](auto in_series, auto water_porosity) {
                                    detail::drag_block<decltype(in_series)::value,
                                                       decltype(water_porosity)::value>(
                                        kernel_at, sk, warr, lanes, start, first, last, dvx, dvy, acc_x,
                                        acc_y);
                                };
                                const std::true_type yes;
                                const std::false_type no;
                                if (series)
                                    grains ? pairs(yes, no) : pairs(yes, yes);
                                else
                                    grains ? pairs(no, no) : pairs(no, yes);
                            });
                    });
                    Real Jx = 0, Jy = 0;
                    for (std::size_t l = 0; l < W; ++l) {
                        Jx += acc_x[l];
                        Jy += acc_y[l];
                    }
                    // Only this band touches soil particle k, and no pair reads a soil velocity but its
                    // own: the soil's kick can follow its pairs at once.
                    soil.v[0][k] += Jx / soil.m[k];
                    soil.v[1][k] += Jy / soil.m[k];
                }
            }
        }
#pragma omp for schedule(static)
        for (std::size_t j = wb; j < we; ++j) {
            water.v[0][j] += dvx[j] / water.m[j];
            water.v[1][j] += dvy[j] / water.m[j];
        }
    }
}

} // namespace granval::sph
