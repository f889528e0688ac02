#pragma once
// Weakly compressible SPH for the water phase. Acts on: fluid particles; from: fluid and wall particles.
//   continuity    drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij                        Monaghan (1992)
//   + delta-SPH   + delta h c0 sum_j V_j psi_ij . grad_i W_ij,
//                 psi_ij = 2 (rho_j - rho_i - rho^H_ji) (x_j - x_i)/|x_ij|^2   Molteni & Colagrossi (2009),
//                 CPC 180, 861, Eq. (9), with the hydrostatic part rho^H_ji removed as Fourtakas et al. (2019),
//                 Comput. Fluids 190, 346, Eq. (14) (linearised: rho^H_ji = rho0 g.(x_j - x_i) / c0^2)
//   momentum      dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij        Monaghan (1992)
//                 + sum_j m_j 2 mu / (rho_i rho_j) (x_ij . grad_i W_ij) / (|x_ij|^2 + eta^2) v_ij + g
//                 laminar viscosity of Morris, Fox & Zhu (1997), J. Comput. Phys. 136, 214, Eq. (8);
//   artificial    Pi_ij = -alpha c0 mu_ij / rho_ij, mu_ij = h v_ij.x_ij / (|x_ij|^2 + eta^2) when v_ij.x_ij < 0
//   viscosity     Monaghan (1992), Eq. (4.1) (no beta term: weakly compressible flows have no shocks).
// Wall particles enter with their extrapolated pressure and density (wall_boundary.hpp), their real velocity
// in the continuity equation and their ghost velocity in the viscous terms; no density diffusion from walls.
// The two-fluid solver's pore water adds the walls' short-range repulsion (models/wall_repulsion.hpp).
// Each fluid pair is evaluated once and its terms added to both particles (CellList::for_each_pair_once:
// half the pair evaluations, rows of one colour in parallel, sums independent of the thread count); the
// wall terms gather per fluid particle.
#include "granval/sph/models/wall_repulsion.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/pair_blocks.hpp"
#include "granval/sph/models/tait.hpp"
#include "granval/sph/operators/wall_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace granval::sph {

template <class Real>
struct WcsphParameters {
    TaitEquationOfState<Real> eos;
    Real dynamic_viscosity = Real(1e-3); ///< mu, Pa s
    Real artificial_viscosity = Real(0.01); ///< alpha (Monaghan), -
    Real density_diffusion = Real(0.1);  ///< delta (Molteni & Colagrossi), -
    WallRepulsion<Real> wall_repulsion{}; ///< on the fluid from wall particles; default off
};

/// Per-particle quotients the pair loops need, computed once per step so that the loops hold no divisions:
/// P = p / rho^2, inverse density, volume m / rho.
template <class Real>
struct PairQuotients {
    std::vector<Real> p_over_rho2, inv_rho, volume;

    template <int Dim>
    void update(const ParticleSet<Dim, Real>& s) {
        const std::size_t n = s.size();
        p_over_rho2.resize(n);
        inv_rho.resize(n);
        volume.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            const Real inv = Real(1) / s.rho[i];
            inv_rho[i] = inv;
            p_over_rho2[i] = s.p[i] * inv * inv;
            volume[i] = s.m[i] * inv;
        }
    }
};

/// Pressure from the density, for every fluid particle.
template <int Dim, class Real>
void update_pressure(const TaitEquationOfState<Real>& eos, ParticleSet<Dim, Real>& fluid) {
    const std::size_t n = fluid.size();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (std::size_t i = 0; i < n; ++i) fluid.p[i] = eos.pressure(fluid.rho[i]);
}

namespace detail {
/// Source arrays of a pair loop: positions, velocities, and three per-particle fields whose meaning the
/// loop gives (continuity: rho, m, volume; momentum: p / rho^2, 1 / rho, m).
template <class Real>
struct PairSource {
    const Real *x, *y, *vx, *vy, *f0, *f1, *f2;
};
} // namespace detail

namespace detail {
/// density_rate with delta given per particle (PerParticleDelta) or uniform (delta_term).
template <class PerParticleDelta, int Dim, class Real, class Kernel>
void density_rate_pairs(PerParticleDelta, const Kernel& kernel, const TaitEquationOfState<Real>& eos,
                        const Vec<Dim, Real>& gravity, const PairSource<Real>& fsrc, std::size_t n,
                        const CellList<Dim, Real>& fluid_cells, const PairSource<Real>& wsrc, std::size_t nw,
                        const CellList<Dim, Real>& wall_cells, const Real* scale, const Real* delta,
                        Real delta_term, Real* drho_out) {
    static_assert(Dim == 2, "the pair loops are written out for 2D");
    constexpr std::size_t W = kPairLanes<Real>;
    const Real c0 = eos.sound_speed;
    const Real hydro = eos.reference_density / (c0 * c0);
    const Real gx = gravity[0], gy = gravity[1];
    const auto kernel_at = kernel.evaluator(); // by value: no divisions, hoisted

    // One block of candidates: lanes l are the partners start + l. i's terms add into its lane array `sum`;
    // with `scatter` (fluid partners), j's terms add into `out`: straight from the lanes in a `full` block,
    // else one by one over the active lanes (for_each_block_scattering).
    auto block = [&](auto scatter, auto full, auto lanes, std::size_t start, int first, int last, Real xi,
                     Real yi, Real vxi, Real vyi, Real rhoi, Real mi, Real voli, Real delta_i,
                     const PairSource<Real> src, const Real* sdelta, Real* out, Real* sum) {
        const Real *const sx = src.x + start, *const sy = src.y + start, *const svx = src.vx + start,
                          *const svy = src.vy + start, *const sm = src.f1 + start;
        constexpr bool fluid = decltype(scatter)::value;
        const Real *const srho = fluid ? src.f0 + start : nullptr, *const svol =
                                                                       fluid ? src.f2 + start : nullptr;
        const Real* const sdel = fluid && PerParticleDelta::value ? sdelta + start : nullptr;
        Real* const oj = fluid ? out + start : nullptr;
        alignas(64) Real tj[decltype(lanes)::value]; // j's terms of a partial block, added after the lanes
        // check-vectorised: the one-lane blocks of sets smaller than a block (for_each_block) stay scalar
#pragma omp simd
        for (int l = 0; l < decltype(lanes)::value; ++l) {
            const Real dx = xi - sx[l], dy = yi - sy[l];
            const Real F = kernel_at.F(std::sqrt(dx * dx + dy * dy));
            const Real vr = (vxi - svx[l]) * dx + (vyi - svy[l]) * dy;
            const bool in = decltype(full)::value || (l >= first && l < last);
            if constexpr (fluid) {
                const Real rho_h = -hydro * (gx * dx + gy * dy); // rho^H_ji = rho0 g.(x_j - x_i) / c0^2
                const Real D = srho[l] - rhoi - rho_h;
                const Real delta_j = PerParticleDelta::value ? sdel[l] : delta_term;
                sum[l] += in ? (sm[l] * vr - delta_i * svol[l] * D) * F : Real(0);
                const Real term_j = (mi * vr + delta_j * voli * D) * F;
                if constexpr (decltype(full)::value)
                    oj[l] += term_j;
                else
                    tj[l] = term_j;
            } else { // walls: m_j v_ij . x_ij F_ij, no density diffusion
                sum[l] += in ? sm[l] * vr * F : Real(0);
            }
        }
        // A partial block's active lanes one by one: AVX2's masked store is microcoded on some CPUs (Zen 3:
        // slower than the scalar adds).
        if constexpr (fluid && !decltype(full)::value)
            for (int l = first; l < last; ++l)
                oj[l] += tj[l];
    };

#pragma omp parallel if (n > kParallelPairThreshold)
    {
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
            drho_out[i] = 0;
        fluid_cells.for_each_pair_once([&](std::size_t i, auto&& partners) {
            const Real xi = fsrc.x[i], yi = fsrc.y[i], vxi = fsrc.vx[i], vyi = fsrc.vy[i], rhoi = fsrc.f0[i];
            const Real mi = fsrc.f1[i], voli = fsrc.f2[i];
            const Real delta_i = PerParticleDelta::value ? delta[i] : delta_term;
            alignas(64) Real acc[W] = {};
            partners([&](std::size_t b, std::size_t e) {
                for_each_block_scattering<Real>(
                    b, e, n, [&](auto full, auto lanes, std::size_t start, int first, int last) {
                        block(std::true_type{}, full, lanes, start, first, last, xi, yi, vxi, vyi, rhoi, mi,
                              voli, delta_i, fsrc, delta, drho_out, acc);
                    });
            });
            const Vec<Dim, Real> pos{{xi, yi}};
            wall_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) {
                for_each_block<Real>(b, e, nw, [&](auto lanes, std::size_t start, int first, int last) {
                    block(std::false_type{}, std::false_type{}, lanes, start, first, last, xi, yi, vxi, vyi,
                          rhoi, mi, voli, delta_i, wsrc, nullptr, nullptr, acc);
                });
            });
            Real drho = 0;
            for (std::size_t l = 0; l < W; ++l)
                drho += acc[l];
            drho_out[i] += drho;
        });
        if (scale) {
#pragma omp for schedule(static)
            for (std::size_t i = 0; i < n; ++i)
                drho_out[i] *= scale[i];
        }
    }
}
} // namespace detail

/// The pair loop of compute_density_rate on arrays: sources {x, y, vx, vy, f0 = the density the diffusion
/// smooths, f1 = the weight of the divergence term (m), f2 = volume} of the n fluid particles, {x, y, vx, vy,
/// -, f1} of the nw walls; per particle i (nullptr = 1 and delta_term)
///     drho_i = scale_i sum_j (f1_j v_ij . x_ij - delta_i f2_j (f0_j - f0_i - rho^H_ji)) F_ij.
/// The two-fluid solver runs it with f0 = rho~, f1 = f2 = V, scale = rho and delta = phi_l delta_term / rho.
/// Fluid pairs are evaluated once and added to both particles (CellList::for_each_pair_once): with
/// D = f0_j - f0_i - rho^H_ji, particle j receives (f1_i v_ij . x_ij + delta_j f2_i D) F_ij. Walls gather.
template <int Dim, class Real, class Kernel>
void density_rate(const Kernel& kernel, const TaitEquationOfState<Real>& eos, const Vec<Dim, Real>& gravity,
                  const detail::PairSource<Real>& fsrc, std::size_t n, const CellList<Dim, Real>& fluid_cells,
                  const detail::PairSource<Real>& wsrc, std::size_t nw, const CellList<Dim, Real>& wall_cells,
                  const Real* scale, const Real* delta, Real delta_term, Real* drho_out) {
    if (delta)
        density_rate_pairs(std::true_type{}, kernel, eos, gravity, fsrc, n, fluid_cells, wsrc, nw, wall_cells,
                           scale, delta, delta_term, drho_out);
    else
        density_rate_pairs(std::false_type{}, kernel, eos, gravity, fsrc, n, fluid_cells, wsrc, nw,
                           wall_cells, scale, delta, delta_term, drho_out);
}

/// Density rate of every fluid particle (continuity + delta-SPH); writes fluid.drho. The loops run over
/// whole candidate ranges without branches (the kernel is zero beyond its support), so they vectorise.
template <int Dim, class Real, class Kernel>
void compute_density_rate(const Kernel& kernel, const WcsphParameters<Real>& par,
                          const Vec<Dim, Real>& gravity, ParticleSet<Dim, Real>& fluid,
                          const PairQuotients<Real>& fq, const CellList<Dim, Real>& fluid_cells,
                          const ParticleSet<Dim, Real>& wall, const CellList<Dim, Real>& wall_cells) {
    const detail::PairSource<Real> fsrc{fluid.x[0].data(), fluid.x[1].data(), fluid.v[0].data(),
                                        fluid.v[1].data(), fluid.rho.data(),  fluid.m.data(),
                                        fq.volume.data()};
    const detail::PairSource<Real> wsrc{wall.x[0].data(), wall.x[1].data(), wall.v[0].data(),
                                        wall.v[1].data(), nullptr,          wall.m.data(),
                                        nullptr};
    const Real delta_term = Real(2) * par.density_diffusion * kernel.h * par.eos.sound_speed;
    const Real* uniform = nullptr; // scale 1, delta_term for every particle
    density_rate(kernel, par.eos, gravity, fsrc, fluid.size(), fluid_cells, wsrc, wall.size(), wall_cells, uniform,
                 uniform, delta_term, fluid.drho.data());
}

/// The pair loop of compute_acceleration on arrays: sources {x, y, vx, vy, P = p/rho^2, 1/rho, m} of the n
/// fluid particles and the nw walls, accelerations written to ax_out, ay_out. The two-fluid solver runs it on
/// the pore water's intrinsic fields (two_fluid_solver.hpp). Fluid pairs are evaluated once
/// (CellList::for_each_pair_once): the pair's G_ij = F_ij (visc_ij v_ij - coef_ij x_ij) is antisymmetric
/// (G_ji = -G_ij), so i receives m_j G_ij and j receives -m_i G_ij. Walls gather.
template <int Dim, class Real, class Kernel>
void momentum_rate(const Kernel& kernel, const WcsphParameters<Real>& par, const Vec<Dim, Real>& gravity,
                   const detail::PairSource<Real>& fsrc, std::size_t n, const CellList<Dim, Real>& fluid_cells,
                   const detail::PairSource<Real>& wsrc, std::size_t nw, const CellList<Dim, Real>& wall_cells,
                   Real* ax_out, Real* ay_out) {
    static_assert(Dim == 2, "the pair loops are written out for 2D");
    constexpr std::size_t W = detail::kPairLanes<Real>;
    const Real h = kernel.h;
    const Real eta2 = Real(0.01) * h * h;
    const Real two_mu = Real(2) * par.dynamic_viscosity;
    const Real half_alpha_c0_h = Real(0.5) * par.artificial_viscosity * par.eos.sound_speed * h;
    const auto kernel_at = kernel.evaluator(); // by value: no divisions, hoisted
    const Real gx = gravity[0], gy = gravity[1];
    const bool repulsion_on = par.wall_repulsion.strength > Real(0);

    // One block of candidates of one source set: positions, the velocities the viscous terms see, P, 1/rho,
    // mass; with `repel`, the walls' repulsion (eta^2 in its 1/r^2 shrinks r0 by 1-3 %); with `scatter`,
    // -m_i G_ij into j's entries of out_x, out_y: straight from the lanes in a `full` block, else one by one
    // over the active lanes (for_each_block_scattering).
    auto block = [&](auto repel, auto scatter, auto full, auto lanes, std::size_t start, int first, int last,
                     Real xi, Real yi, Real vxi, Real vyi, Real Pi, Real invi, Real mi,
                     const detail::PairSource<Real> src, Real* out_x, Real* out_y, Real* sum_x, Real* sum_y) {
        const Real *const sx = src.x + start, *const sy = src.y + start, *const svx = src.vx + start,
                          *const svy = src.vy + start;
        const Real *const sP = src.f0 + start, *const sinv = src.f1 + start, *const sm = src.f2 + start;
        Real *const ox = decltype(scatter)::value ? out_x + start : nullptr, *const oy =
                                                                                 decltype(scatter)::value
                                                                                     ? out_y + start
                                                                                     : nullptr;
        alignas(64) Real tx[decltype(lanes)::value], ty[decltype(lanes)::value]; // j's terms, partial block
        // a local copy: the lanes load no captured field (else GCC leaves the loop scalar)
        const WallRepulsion<Real> rep_at = par.wall_repulsion;
#pragma omp simd
        for (int l = 0; l < decltype(lanes)::value; ++l) {
            const Real dx = xi - sx[l], dy = yi - sy[l];
            const Real r2 = dx * dx + dy * dy;
            const Real F = kernel_at.F(std::sqrt(r2));
            const Real vx = vxi - svx[l], vy = vyi - svy[l];
            const Real vr = std::min(Real(0), vx * dx + vy * dy);
            const Real inv_r2 = Real(1) / (r2 + eta2);
            // Pi_ij = -alpha c0 h v.r / ((r^2 + eta^2) rho_ij), rho_ij^-1 = (1/rho_i + 1/rho_j) / 2
            const Real coef = Pi + sP[l] - half_alpha_c0_h * vr * inv_r2 * (invi + sinv[l]);
            const Real visc = two_mu * invi * sinv[l] * r2 * inv_r2;
            const bool in = decltype(full)::value || (l >= first && l < last);
            const Real Gx = F * (visc * vx - coef * dx), Gy = F * (visc * vy - coef * dy);
            Real fx = in ? sm[l] * Gx : Real(0), fy = in ? sm[l] * Gy : Real(0);
            if constexpr (decltype(repel)::value) {
                const Real rep = in ? rep_at.factor(inv_r2) : Real(0);
                fx += rep * dx;
                fy += rep * dy;
            }
            sum_x[l] += fx;
            sum_y[l] += fy;
            if constexpr (decltype(scatter)::value) {
                const Real jx = mi * Gx, jy = mi * Gy;
                if constexpr (decltype(full)::value) {
                    ox[l] -= jx;
                    oy[l] -= jy;
                } else {
                    tx[l] = jx;
                    ty[l] = jy;
                }
            }
        }
        if constexpr (decltype(scatter)::value && !decltype(full)::value)
            for (int l = first; l < last; ++l) {
                ox[l] -= tx[l];
                oy[l] -= ty[l];
            }
    };

#pragma omp parallel if (n > kParallelPairThreshold)
    {
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            ax_out[i] = gx;
            ay_out[i] = gy;
        }
        fluid_cells.for_each_pair_once([&](std::size_t i, auto&& partners) {
            alignas(64) Real acc_x[W] = {};
            alignas(64) Real acc_y[W] = {};
            const Real xi = fsrc.x[i], yi = fsrc.y[i], vxi = fsrc.vx[i], vyi = fsrc.vy[i];
            const Real Pi = fsrc.f0[i], invi = fsrc.f1[i], mi = fsrc.f2[i];
            const std::false_type no;
            const std::true_type yes;
            partners([&](std::size_t b, std::size_t e) {
                detail::for_each_block_scattering<Real>(
                    b, e, n, [&](auto full, auto lanes, std::size_t start, int first, int last) {
                        block(no, yes, full, lanes, start, first, last, xi, yi, vxi, vyi, Pi, invi, mi, fsrc,
                              ax_out, ay_out, acc_x, acc_y);
                    });
            });
            const Vec<Dim, Real> pos{{xi, yi}};
            wall_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) {
                detail::for_each_block<Real>(
                    b, e, nw, [&](auto lanes, std::size_t start, int first, int last) {
                        if (repulsion_on) // single-phase water (strength 0) skips the term
                            block(yes, no, no, lanes, start, first, last, xi, yi, vxi, vyi, Pi, invi, mi,
                                  wsrc, nullptr, nullptr, acc_x, acc_y);
                        else
                            block(no, no, no, lanes, start, first, last, xi, yi, vxi, vyi, Pi, invi, mi, wsrc,
                                  nullptr, nullptr, acc_x, acc_y);
                    });
            });
            Real ax = 0, ay = 0;
            for (std::size_t l = 0; l < W; ++l) {
                ax += acc_x[l];
                ay += acc_y[l];
            }
            ax_out[i] += ax;
            ay_out[i] += ay;
        });
    }
}

/// Acceleration of every fluid particle (pressure, viscosity, gravity); writes fluid.a. Branch-free like
/// compute_density_rate; the mean density of the artificial viscosity is taken as 2 / (1/rho_i + 1/rho_j)
/// (the same as the arithmetic mean to O((drho/rho)^2) = 1e-4) so that the loop holds no division by it.
template <int Dim, class Real, class Kernel>
void compute_acceleration(const Kernel& kernel, const WcsphParameters<Real>& par,
                          const Vec<Dim, Real>& gravity, ParticleSet<Dim, Real>& fluid,
                          const PairQuotients<Real>& fq, const CellList<Dim, Real>& fluid_cells,
                          const ParticleSet<Dim, Real>& wall, const PairQuotients<Real>& wq,
                          const WallState<Dim, Real>& wall_state, const CellList<Dim, Real>& wall_cells) {
    // The viscous terms see the fluid's velocities and the walls' ghost velocities.
    const detail::PairSource<Real> fsrc{fluid.x[0].data(), fluid.x[1].data(),     fluid.v[0].data(),
                                        fluid.v[1].data(), fq.p_over_rho2.data(), fq.inv_rho.data(),
                                        fluid.m.data()};
    const detail::PairSource<Real> wsrc{wall.x[0].data(),
                                        wall.x[1].data(),
                                        wall_state.ghost_v[0].data(),
                                        wall_state.ghost_v[1].data(),
                                        wq.p_over_rho2.data(),
                                        wq.inv_rho.data(),
                                        wall.m.data()};
    momentum_rate(kernel, par, gravity, fsrc, fluid.size(), fluid_cells, wsrc, wall.size(), wall_cells, fluid.a[0].data(),
                  fluid.a[1].data());
}

} // namespace granval::sph
