#pragma once
// The pair operators of the dry-soil SPH solver (Bui, Fukagawa, Sako & Ohno 2008, Int. J. Numer. Anal. Meth.
// Geomech. 32, 1537) on arrays, as wcsph.hpp has them for the water; SoilSolver (soil_solver.hpp) prepares
// the per-particle fields and assembles the sources. Acts on: soil particles; from: soil and wall particles.
//   velocity gradient  L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij          (walls: ghost velocity)
//   continuity         drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij        (walls: ghost velocity)
//   momentum           dv_i/dt = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij 1
//                                         + (R_i + R_j) f_ij^n) . grad_i W_ij + g
//   artificial viscosity Pi_ij = -alpha c h v_ij.x_ij / ((|x_ij|^2 + 0.01 h^2) rho_ij) for v_ij.x_ij < 0,
//                      c the elastic P-wave speed (Monaghan 1992; Bui et al. 2008 Eq. 39, beta = 0)
//   artificial stress  R_i: in the principal axes R'_k = -eps sigma'_k / rho_i^2 where sigma'_k > 0
//                      (tension), 0 otherwise; f_ij = W(r_ij)/W(dx), n = 4 (Gray, Monaghan & Swift 2001,
//                      Comput. Methods Appl. Mech. Eng. 190, 6641, Eqs. 4.12-4.16; Bui et al. 2008 Eq. 40)
// Walls enter with their extrapolated stress, fixed mass and density, their ghost velocity and R = 0
// (soil_wall_boundary.hpp). The loops run branch-free over lane blocks of the candidate ranges (the kernel is
// zero beyond its support and every term vanishes for j = i), so they vectorise; the blocks' lane sums
// (pair_blocks.hpp) replaced a simd reduction per range and its scalar remainder, which had made the soil's
// momentum cost five times the water's per particle (two-fluid step 1.16x faster in float,
// docs/benchmarks.md).
#include "granval/sph/models/stress.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/pair_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace granval::sph {

/// Source arrays of the velocity gradient and continuity: positions, velocities (walls: the ghost velocity),
/// mass and volume m / rho.
template <class Real>
struct SoilKinematicSource {
    const Real *x, *y, *vx, *vy, *m, *volume;
};

/// Source arrays of the momentum: positions, velocities (walls: the ghost velocity), mass, density,
/// sigma / rho^2 (xx, yy, xy) and the artificial stress R (xx, yy, xy; walls: 0).
template <class Real>
struct SoilStressSource {
    const Real *x, *y, *vx, *vy, *m, *rho;
    const Real *sxx, *syy, *sxy, *rxx, *ryy, *rxy;
};

/// Constants of the momentum's pair term.
template <class Real>
struct SoilMomentumParameters {
    Real artificial_viscosity; ///< alpha of Pi_ij, -
    Real wave_speed;           ///< c of Pi_ij: the elastic P-wave speed, m/s
    Real w_dx;                 ///< W(dx), the reference of f_ij = W(r_ij)/W(dx)
};

/// Velocity gradient L_i (into L_out) and continuity drho_i/dt (into drho_out) of the n soil particles, from
/// the soil (cell list soil_cells) and the wall_count walls (wall_cells).
template <int Dim, class Real, class Kernel>
void soil_velocity_gradient_and_density_rate(const Kernel& kernel, const SoilKinematicSource<Real>& soil,
                                             std::size_t n, const CellList<Dim, Real>& soil_cells,
                                             const SoilKinematicSource<Real>& wall, std::size_t wall_count,
                                             const CellList<Dim, Real>& wall_cells,
                                             VelocityGradient<2, Real>* L_out, Real* drho_out) {
    static_assert(Dim == 2, "the pair loops are written out for 2D");
    constexpr std::size_t W = detail::kPairLanes<Real>;
    const auto kernel_at = kernel.evaluator(); // by value: no divisions, hoisted (kernels.hpp)
#pragma omp parallel for schedule(static) if (n > kSoilParallelThreshold)
    for (std::size_t i = 0; i < n; ++i) {
        const Real xi = soil.x[i], yi = soil.y[i], vxi = soil.vx[i], vyi = soil.vy[i];
        // lane sums of L (00, 01, 10, 11) and of drho (pair_blocks.hpp)
        alignas(64) Real s00[W] = {}, s01[W] = {}, s10[W] = {}, s11[W] = {}, sd[W] = {};
        // one block of candidates of one source set (v: the soil's, or the walls' ghost velocity);
        // dv = v_j - v_i, grad_i W = F (x_i - x_j)
        auto block = [&](auto lanes, std::size_t start, int first, int last,
                         const SoilKinematicSource<Real> src, Real* a00, Real* a01, Real* a10, Real* a11,
                         Real* ad) {
            const Real *const sx = src.x + start, *const sy = src.y + start, *const svx = src.vx + start,
                              *const svy = src.vy + start;
            const Real *const sm = src.m + start, *const svol = src.volume + start;
#pragma omp simd
            for (int l = 0; l < decltype(lanes)::value; ++l) {
                const Real dx = xi - sx[l], dy = yi - sy[l];
                const Real dvx = svx[l] - vxi, dvy = svy[l] - vyi;
                const Real F0 = kernel_at.F(std::sqrt(dx * dx + dy * dy));
                const Real F = l >= first && l < last ? F0 : Real(0);
                const Real vF = svol[l] * F;
                a00[l] += vF * dvx * dx;
                a01[l] += vF * dvx * dy;
                a10[l] += vF * dvy * dx;
                a11[l] += vF * dvy * dy;
                ad[l] -= sm[l] * (dvx * dx + dvy * dy) * F;
            }
        };
        const Vec<Dim, Real> pos{{xi, yi}};
        auto visit = [&](const CellList<Dim, Real>& cells, std::size_t count,
                         const SoilKinematicSource<Real>& src) {
            cells.for_each_range(pos, [&](std::size_t b, std::size_t e) {
                detail::for_each_block<Real>(
                    b, e, count, [&](auto lanes, std::size_t start, int first, int last) {
                        block(lanes, start, first, last, src, s00, s01, s10, s11, sd);
                    });
            });
        };
        visit(soil_cells, n, soil);
        visit(wall_cells, wall_count, wall);
        Real l00 = 0, l01 = 0, l10 = 0, l11 = 0, drho = 0;
        for (std::size_t l = 0; l < W; ++l) {
            l00 += s00[l];
            l01 += s01[l];
            l10 += s10[l];
            l11 += s11[l];
            drho += sd[l];
        }
        VelocityGradient<2, Real> L;
        L(0, 0) = l00;
        L(0, 1) = l01;
        L(1, 0) = l10;
        L(1, 1) = l11;
        L_out[i] = L;
        drho_out[i] = drho;
    }
}

/// The momentum's pair sum (artificial viscosity and stress included, no gravity) of the n soil particles
/// into ax_out, ay_out, from the soil (soil_cells) and the wall_count walls (wall_cells); floor_x_out,
/// floor_y_out get the share of it from the wall particles whose wall_on_floor is 1 (0 for the others), the
/// floor force that coulomb_floor_friction completes (soil_wall_boundary.hpp).
template <int Dim, class Real, class Kernel>
void soil_momentum_rate(const Kernel& kernel, const SoilMomentumParameters<Real>& par,
                        const SoilStressSource<Real>& soil, std::size_t n,
                        const CellList<Dim, Real>& soil_cells, const SoilStressSource<Real>& wall,
                        std::size_t wall_count, const Real* wall_on_floor,
                        const CellList<Dim, Real>& wall_cells, Real* ax_out, Real* ay_out, Real* floor_x_out,
                        Real* floor_y_out) {
    static_assert(Dim == 2, "the pair loops are written out for 2D");
    const Real h = kernel.h, eta2 = Real(0.01) * h * h;
    const auto kernel_at = kernel.evaluator();
    // Pi_ij = -alpha c h v.x / ((r^2 + eta^2) (rho_i + rho_j) / 2)
    const Real two_alpha_c_h = Real(2) * par.artificial_viscosity * par.wave_speed * h;
    const Real inv_wdx = Real(1) / par.w_dx;
    constexpr std::size_t W = detail::kPairLanes<Real>;
#pragma omp parallel for schedule(static) if (n > kSoilParallelThreshold)
    for (std::size_t i = 0; i < n; ++i) {
        const Real xi = soil.x[i], yi = soil.y[i], vxi = soil.vx[i], vyi = soil.vy[i], rhoi = soil.rho[i];
        const Real Sxx = soil.sxx[i], Syy = soil.syy[i], Sxy = soil.sxy[i];
        const Real Rxx = soil.rxx[i], Ryy = soil.ryy[i], Rxy = soil.rxy[i];
        // lane sums of the force and of the floor's share of it (pair_blocks.hpp)
        alignas(64) Real acc_x[W] = {}, acc_y[W] = {}, acc_fx[W] = {}, acc_fy[W] = {};
        // one block of candidates of one source set (v: the soil's, or the walls' ghost velocity); with the
        // walls' floor flags, also the floor's share of the force
        auto block = [&](auto walls, auto lanes, std::size_t start, int first, int last,
                         const SoilStressSource<Real> src, const Real* floor_flags, Real* sum_x, Real* sum_y,
                         Real* sum_fx, Real* sum_fy) {
            const Real *const sx = src.x + start, *const sy = src.y + start, *const svx = src.vx + start,
                              *const svy = src.vy + start;
            const Real *const sm = src.m + start, *const srho = src.rho + start;
            const Real *const sxx = src.sxx + start, *const syy = src.syy + start,
                              *const sxy = src.sxy + start;
            const Real *const rxx = src.rxx + start, *const ryy = src.ryy + start,
                              *const rxy = src.rxy + start;
            // the floor flags exist for the walls only (the soil passes nullptr, never offset)
            [[maybe_unused]] const Real* const on_floor =
                decltype(walls)::value ? floor_flags + start : nullptr;
#pragma omp simd
            for (int l = 0; l < decltype(lanes)::value; ++l) {
                const Real dx = xi - sx[l], dy = yi - sy[l];
                const Real r2 = dx * dx + dy * dy;
                const Real r = std::sqrt(r2);
                const Real vr = std::min(Real(0), (vxi - svx[l]) * dx + (vyi - svy[l]) * dy);
                const Real pi = -two_alpha_c_h * vr / ((r2 + eta2) * (rhoi + srho[l]));
                const Real f = kernel_at.W(r) * inv_wdx;
                const Real f4 = (f * f) * (f * f);
                const Real txx = Sxx + sxx[l] + f4 * (Rxx + rxx[l]) - pi;
                const Real tyy = Syy + syy[l] + f4 * (Ryy + ryy[l]) - pi;
                const Real txy = Sxy + sxy[l] + f4 * (Rxy + rxy[l]);
                const Real mF0 = sm[l] * kernel_at.F(r);
                const Real mF = l >= first && l < last ? mF0 : Real(0);
                const Real fx = mF * (txx * dx + txy * dy), fy = mF * (txy * dx + tyy * dy);
                sum_x[l] += fx;
                sum_y[l] += fy;
                if constexpr (decltype(walls)::value) {
                    sum_fx[l] += on_floor[l] * fx;
                    sum_fy[l] += on_floor[l] * fy;
                }
            }
        };
        const Vec<Dim, Real> pos{{xi, yi}};
        soil_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) {
            detail::for_each_block<Real>(b, e, n, [&](auto lanes, std::size_t start, int first, int last) {
                block(std::false_type{}, lanes, start, first, last, soil, nullptr, acc_x, acc_y, acc_fx,
                      acc_fy);
            });
        });
        wall_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) {
            detail::for_each_block<Real>(b, e, wall_count,
                                         [&](auto lanes, std::size_t start, int first, int last) {
                                             block(std::true_type{}, lanes, start, first, last, wall,
                                                   wall_on_floor, acc_x, acc_y, acc_fx, acc_fy);
                                         });
        });
        Real ax = 0, ay = 0, floor_x = 0, floor_y = 0;
        for (std::size_t l = 0; l < W; ++l) {
            ax += acc_x[l];
            ay += acc_y[l];
            floor_x += acc_fx[l];
            floor_y += acc_fy[l];
        }
        ax_out[i] = ax;
        ay_out[i] = ay;
        floor_x_out[i] = floor_x;
        floor_y_out[i] = floor_y;
    }
}

} // namespace granval::sph
