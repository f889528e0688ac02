#pragma once
// Fixed wall particles with pressure extrapolated from the fluid: Adami, Hu & Adams (2012), J. Comput.
// Phys. 231, 7057, Eqs. (22)-(28). Acts on: wall particles (p, rho, ghost velocity); from: fluid particles.
//   p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf          (Eq. 27)
//   v~_w = sum_f v_f W_wf / sum_f W_wf;  no-slip ghost velocity 2 v_w - v~_w (Eq. 22), free-slip v~_w
//   rho_w from p_w through the fluid's equation of state (Eq. 28), and the wall mass rho_w V_w with the fixed
//   volume V_w = dx^Dim: the wall must carry the same mass-to-volume ratio as the fluid next to it, or the
//   p_i/rho_i^2 sum_j m_j grad W_ij part of the symmetric pressure gradient no longer vanishes at the wall
//   (with m_w = rho0 V_w the first fluid layer of a 0.1 m deep tank loses 17 % of its support).
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/models/tait.hpp"

#include <algorithm>

namespace granval::sph {

enum class WallCondition { NoSlip, FreeSlip };

template <int Dim, class Real>
struct WallState {
    std::array<std::vector<Real>, Dim> ghost_v; ///< m/s, velocity the fluid sees in viscous terms
    Real volume = 0;                            ///< m^Dim, volume of one wall particle
};

/// `density`: the fluid density that carries the pressure gradient in the body-force term, one per fluid
/// particle; nullptr = fluid.rho. The two-fluid pore water passes its intrinsic density rho~ = rho / phi_l,
/// so the walls then carry rho~_w and m_w = rho~_w V_w.
template <int Dim, class Real, class Kernel>
void extrapolate_wall_state(const Kernel& kernel, const TaitEquationOfState<Real>& eos,
                            const Vec<Dim, Real>& gravity, WallCondition condition,
                            ParticleSet<Dim, Real>& wall, WallState<Dim, Real>& state,
                            const ParticleSet<Dim, Real>& fluid, const CellList<Dim, Real>& fluid_cells,
                            const Real* density = nullptr) {
    const Real* rho_f = density ? density : fluid.rho.data();
    const std::size_t nw = wall.size();
    for (int d = 0; d < Dim; ++d)
        state.ghost_v[d].resize(nw);
    const Real support2 = kernel.support() * kernel.support();
    const Real rho0 = eos.reference_density;
#pragma omp parallel for schedule(static) if (nw > kParallelPairThreshold)
    for (std::size_t w = 0; w < nw; ++w) {
        const Vec<Dim, Real> xw = wall.position(w);
        Real sum_w = 0, sum_pw = 0, sum_rho_r_g = 0;
        Vec<Dim, Real> sum_v{};
        fluid_cells.for_each_range(xw, [&](std::size_t b, std::size_t e) {
            for (std::size_t j = b; j < e; ++j) {
                Vec<Dim, Real> r;
                for (int d = 0; d < Dim; ++d)
                    r[d] = xw[d] - fluid.x[d][j];
                const Real r2 = norm2(r);
                if (r2 >= support2) continue;
                const Real wk = kernel.W(std::sqrt(r2));
                sum_w += wk;
                sum_pw += fluid.p[j] * wk;
                sum_rho_r_g += rho_f[j] * dot(gravity, r) * wk;
                for (int d = 0; d < Dim; ++d)
                    sum_v[d] += fluid.v[d][j] * wk;
            }
        });
        if (sum_w > Real(0)) {
            // Clamped at zero: a negative wall pressure would pull the free surface up the wall (Adami et al.
            // 2012 allow it; for free-surface flows in a tank it makes water climb and stick to the walls).
            const Real pw = std::max(Real(0), (sum_pw + sum_rho_r_g) / sum_w);
            wall.p[w] = pw;
            wall.rho[w] = eos.density(pw);
            wall.m[w] = wall.rho[w] * state.volume;
            for (int d = 0; d < Dim; ++d) {
                const Real vt = sum_v[d] / sum_w;
                state.ghost_v[d][w] = condition == WallCondition::NoSlip ? Real(2) * wall.v[d][w] - vt : vt;
            }
        } else {
            wall.p[w] = 0;
            wall.rho[w] = rho0;
            wall.m[w] = rho0 * state.volume;
            for (int d = 0; d < Dim; ++d)
                state.ghost_v[d][w] = wall.v[d][w];
        }
    }
}

} // namespace granval::sph
