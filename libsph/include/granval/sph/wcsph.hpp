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
#include "granval/sph/neighbours.hpp"
#include "granval/sph/tait.hpp"
#include "granval/sph/wall_boundary.hpp"

namespace granval::sph {

template <class Real>
struct WcsphParameters {
    TaitEquationOfState<Real> eos;
    Real dynamic_viscosity = Real(1e-3); ///< mu, Pa s
    Real artificial_viscosity = Real(0.01); ///< alpha (Monaghan), -
    Real density_diffusion = Real(0.1);  ///< delta (Molteni & Colagrossi), -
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

/// Density rate of every fluid particle (continuity + delta-SPH); writes fluid.drho. The loops run over
/// whole candidate ranges without branches (the kernel is zero beyond its support and every term vanishes
/// for j = i), so they vectorise.
template <int Dim, class Real, class Kernel>
void compute_density_rate(const Kernel& kernel, const WcsphParameters<Real>& par, const Vec<Dim, Real>& gravity,
                          ParticleSet<Dim, Real>& fluid, const PairQuotients<Real>& fq, const CellList<Dim, Real>& fluid_cells,
                          const ParticleSet<Dim, Real>& wall, const CellList<Dim, Real>& wall_cells) {
    static_assert(Dim == 2, "the pair loops are written out for 2D");
    const std::size_t n = fluid.size();
    const Real c0 = par.eos.sound_speed;
    const Real delta_term = Real(2) * par.density_diffusion * kernel.h * c0;
    const Real hydro = par.eos.reference_density / (c0 * c0);
    const Real gx = gravity[0], gy = gravity[1];
    const auto gradient = kernel.gradient_factor();
    const Real *fx = fluid.x[0].data(), *fy = fluid.x[1].data();
    const Real *fvx = fluid.v[0].data(), *fvy = fluid.v[1].data();
    const Real *frho = fluid.rho.data(), *fm = fluid.m.data(), *fvol = fq.volume.data();
    const Real *wx = wall.x[0].data(), *wy = wall.x[1].data();
    const Real *wvx = wall.v[0].data(), *wvy = wall.v[1].data(), *wm = wall.m.data();

#pragma omp parallel for schedule(static) if (n > kParallelPairThreshold)
    for (std::size_t i = 0; i < n; ++i) {
        const Real xi = fx[i], yi = fy[i], vxi = fvx[i], vyi = fvy[i], rhoi = frho[i];
        Real drho = 0;
        const Vec<Dim, Real> pos{{xi, yi}};
        // The source arrays are parameters, not captures: read through the closure, GCC cannot prove them
        // loop-invariant and gathers them lane by lane.
        auto fluid_sum = [&](std::size_t b, std::size_t e, const Real* sx, const Real* sy, const Real* svx,
                             const Real* svy, const Real* srho, const Real* sm, const Real* svol) {
            Real sum = 0;
#pragma omp simd reduction(+ : sum)
            for (std::size_t j = b; j < e; ++j) {
                const Real dx = xi - sx[j], dy = yi - sy[j];
                const Real F = gradient(std::sqrt(dx * dx + dy * dy));
                const Real vr = (vxi - svx[j]) * dx + (vyi - svy[j]) * dy;
                const Real rho_h = -hydro * (gx * dx + gy * dy); // rho^H_ji = rho0 g.(x_j - x_i) / c0^2
                sum += (sm[j] * vr - delta_term * svol[j] * (srho[j] - rhoi - rho_h)) * F;
            }
            drho += sum;
        };
        auto wall_sum = [&](std::size_t b, std::size_t e, const Real* sx, const Real* sy, const Real* svx,
                            const Real* svy, const Real* sm) {
            Real sum = 0;
#pragma omp simd reduction(+ : sum)
            for (std::size_t j = b; j < e; ++j) {
                const Real dx = xi - sx[j], dy = yi - sy[j];
                sum += sm[j] * ((vxi - svx[j]) * dx + (vyi - svy[j]) * dy) * gradient(std::sqrt(dx * dx + dy * dy));
            }
            drho += sum;
        };
        fluid_cells.for_each_range(pos,
                                   [&](std::size_t b, std::size_t e) { fluid_sum(b, e, fx, fy, fvx, fvy, frho, fm, fvol); });
        wall_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) { wall_sum(b, e, wx, wy, wvx, wvy, wm); });
        fluid.drho[i] = drho;
    }
}

/// Acceleration of every fluid particle (pressure, viscosity, gravity); writes fluid.a. Branch-free like
/// compute_density_rate; the mean density of the artificial viscosity is taken as 2 / (1/rho_i + 1/rho_j)
/// (the same as the arithmetic mean to O((drho/rho)^2) = 1e-4) so that the loop holds no division by it.
template <int Dim, class Real, class Kernel>
void compute_acceleration(const Kernel& kernel, const WcsphParameters<Real>& par, const Vec<Dim, Real>& gravity,
                          ParticleSet<Dim, Real>& fluid, const PairQuotients<Real>& fq, const CellList<Dim, Real>& fluid_cells,
                          const ParticleSet<Dim, Real>& wall, const PairQuotients<Real>& wq,
                          const WallState<Dim, Real>& wall_state, const CellList<Dim, Real>& wall_cells) {
    static_assert(Dim == 2, "the pair loops are written out for 2D");
    const std::size_t n = fluid.size();
    const Real h = kernel.h;
    const Real eta2 = Real(0.01) * h * h;
    const Real two_mu = Real(2) * par.dynamic_viscosity;
    const Real half_alpha_c0_h = Real(0.5) * par.artificial_viscosity * par.eos.sound_speed * h;
    const auto gradient = kernel.gradient_factor();
    const Real *fx = fluid.x[0].data(), *fy = fluid.x[1].data();
    const Real *fvx = fluid.v[0].data(), *fvy = fluid.v[1].data();
    const Real *fP = fq.p_over_rho2.data(), *finv = fq.inv_rho.data(), *fm = fluid.m.data();
    const Real *wx = wall.x[0].data(), *wy = wall.x[1].data();
    const Real *gvx = wall_state.ghost_v[0].data(), *gvy = wall_state.ghost_v[1].data();
    const Real *wP = wq.p_over_rho2.data(), *winv = wq.inv_rho.data(), *wm = wall.m.data();

#pragma omp parallel for schedule(static) if (n > kParallelPairThreshold)
    for (std::size_t i = 0; i < n; ++i) {
        const Real xi = fx[i], yi = fy[i], vxi = fvx[i], vyi = fvy[i];
        const Real Pi = fP[i], invi = finv[i];
        Real ax = 0, ay = 0;
        const Vec<Dim, Real> pos{{xi, yi}};
        // Sum over the candidates [b, e) of one source set: positions, the velocities the viscous terms see,
        // P, 1/rho, mass. Local accumulators, so the loop is a plain SIMD reduction.
        auto pair_sum = [&](std::size_t b, std::size_t e, const Real* sx, const Real* sy, const Real* svx,
                            const Real* svy, const Real* sP, const Real* sinv, const Real* sm) {
            Real sum_x = 0, sum_y = 0;
#pragma omp simd reduction(+ : sum_x, sum_y)
            for (std::size_t j = b; j < e; ++j) {
                const Real dx = xi - sx[j], dy = yi - sy[j];
                const Real r2 = dx * dx + dy * dy;
                const Real F = gradient(std::sqrt(r2));
                const Real vx = vxi - svx[j], vy = vyi - svy[j];
                const Real vr = std::min(Real(0), vx * dx + vy * dy);
                const Real inv_r2 = Real(1) / (r2 + eta2);
                // Pi_ij = -alpha c0 h v.r / ((r^2 + eta^2) rho_ij), rho_ij^-1 = (1/rho_i + 1/rho_j) / 2
                const Real coef = Pi + sP[j] - half_alpha_c0_h * vr * inv_r2 * (invi + sinv[j]);
                const Real visc = two_mu * invi * sinv[j] * r2 * inv_r2;
                const Real mF = sm[j] * F;
                sum_x += mF * (visc * vx - coef * dx);
                sum_y += mF * (visc * vy - coef * dy);
            }
            ax += sum_x;
            ay += sum_y;
        };
        fluid_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) { pair_sum(b, e, fx, fy, fvx, fvy, fP, finv, fm); });
        wall_cells.for_each_range(pos, [&](std::size_t b, std::size_t e) { pair_sum(b, e, wx, wy, gvx, gvy, wP, winv, wm); });
        fluid.a[0][i] = ax + gravity[0];
        fluid.a[1][i] = ay + gravity[1];
    }
}

} // namespace granval::sph
