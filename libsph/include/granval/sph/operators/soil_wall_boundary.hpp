#pragma once
// Fixed wall particles of the soil (tank walls and the gate) carrying an extrapolated stress and a ghost
// velocity: the stress form of Adami, Hu & Adams 2012 (J. Comput. Phys. 231, 7057, Eq. 27) as used for soil
// by Bui et al. 2008 (Int. J. Numer. Anal. Meth. Geomech. 32, 1537). Acts on: wall particles (stress, ghost
// velocity); from: soil particles.
//   sigma_w = (sum_s sigma_s W_ws - 1 sum_s rho_s b_s . r_ws W_ws) / sum_s W_ws,  r_ws = x_w - x_s,
//   b_s = g + a_s: gravity plus the soil particle's external acceleration (the pore fluid's interaction force
//   per unit soil mass when submerged: the skeleton then carries the buoyant weight and any seepage force);
//   v~_w = sum_s v_s W_ws / sum_s W_ws; ghost velocity no-slip 2 v_w - v~_w, free-slip the mirror of v~_w in
//   the wall plane (tangential kept, normal reversed, moving with the wall's normal speed) with the wall
//   shear stress mirrored (-sigma_xy).
// A basal Coulomb friction angle phi_b makes the floor free-slip with its shear stress capped at
// tan(phi_b) |sigma_yy|. Coulomb floor friction (soil.floor_friction, on by default): the floor's share of
// a sliding particle's wall force is completed to kinetic Coulomb friction, mu = tan(phi_b), or tan(theta) on
// a no-slip floor (a rough base of the same grains is no weaker than the grains' own friction), where the
// extrapolated stress resists the slip less; particles at the tension cut-off carry no stress and would
// otherwise slide on the floor without friction (docs/models.md, docs/validation.md).
#include "granval/sph/models/stress.hpp"
#include "granval/sph/base/neighbours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace granval::sph {

/// Wall-extrapolation loops (tens of candidates per wall particle, most walls with none) and the stress
/// update (a few hundred flops per particle) are worth two threads from about a thousand particles.
inline constexpr std::size_t kWallParallelThreshold = 1024;

/// How the soil meets its walls.
template <class Real>
struct SoilWallCondition {
    bool free_slip = false;    ///< mirror the tangential velocity and the shear stress (else no-slip)
    Real basal_tan = 0;        ///< tan(phi_b) of a frictional floor; 0 = the floor follows free_slip
    std::int64_t gate_id0 = 0; ///< wall particles with id >= gate_id0 belong to the gate (facing -x)
    bool gate_free_slip = false; ///< the same for the gate's particles (gate.wall_condition)
};

/// Kinetic Coulomb friction of the floor (at rest) on one soil particle sliding at vx: (fx, fy) is the floor
/// wall particles' share of its acceleration, fy > 0 the normal acceleration the floor gives (for a basal
/// particle it carries the weight of the pile above). Where the floor resists the slip with less than
/// mu fy, the difference is added against the slip, at most |vx| / dt so that friction cannot reverse the
/// slip within a step of dt. Returns what to add to the particle's a_x. The floor's own tangential force is
/// never removed, so a particle at rest keeps the stress-borne traction that holds it.
template <class Real>
[[nodiscard]] Real coulomb_floor_friction(Real vx, Real fx, Real fy, Real mu, Real dt) {
    if (!(mu > Real(0)) || !(fy > Real(0)) || vx == Real(0)) return Real(0);
    const Real s = vx > Real(0) ? Real(1) : Real(-1);
    const Real missing = mu * fy + s * fx; // Coulomb minus the resistance the floor gives already
    if (!(missing > Real(0))) return Real(0);
    const Real cap = dt > Real(0) ? std::abs(vx) / dt : missing;
    return -s * std::min(missing, cap);
}

/// Wall normal pointing into the tank: floor (y < 0), left wall (x < 0), right wall, gate facing -x.
template <int Dim, class Real>
[[nodiscard]] Vec<Dim, Real> soil_wall_normal(const ParticleSet<Dim, Real>& wall, std::size_t w,
                                              std::int64_t gate_id0) {
    if (wall.id[w] >= gate_id0) return {{Real(-1), Real(0)}};
    const Real x = wall.x[0][w], y = wall.x[1][w];
    if (y < 0) return {{Real(0), Real(1)}};
    if (x < 0) return {{Real(1), Real(0)}};
    return {{Real(-1), Real(0)}};
}

/// Whether wall particle w is part of the floor (below y = 0 and not the gate): the particles whose normal is
/// +y, which the basal friction and the Coulomb floor friction act through.
template <int Dim, class Real>
[[nodiscard]] bool is_soil_floor(const ParticleSet<Dim, Real>& wall, std::size_t w, std::int64_t gate_id0) {
    return wall.id[w] < gate_id0 && wall.x[1][w] < Real(0);
}

/// Fills wall_stress and ghost_v (one per wall particle) from the soil next to each wall particle.
/// `external_a` is empty or one acceleration per soil particle (indexed like `soil`).
template <int Dim, class Real, class Kernel>
void extrapolate_soil_wall_state(const Kernel& kernel, const ParticleSet<Dim, Real>& wall,
                                 const ParticleSet<Dim, Real>& soil, const CellList<Dim, Real>& soil_cells,
                                 const std::vector<SymTensor<2, Real>>& stress, const Vec<Dim, Real>& gravity,
                                 const std::array<std::vector<Real>, Dim>& external_a,
                                 const SoilWallCondition<Real>& condition,
                                 std::vector<SymTensor<2, Real>>& wall_stress,
                                 std::array<std::vector<Real>, Dim>& ghost_v) {
    using Tensor = SymTensor<2, Real>;
    const std::size_t nw = wall.size();
    wall_stress.assign(nw, Tensor{});
    for (int d = 0; d < Dim; ++d)
        ghost_v[d].resize(nw);
    const Real support2 = kernel.support() * kernel.support();
    const bool external = !external_a[0].empty();
#pragma omp parallel for schedule(static) if (nw > kWallParallelThreshold)
    for (std::size_t w = 0; w < nw; ++w) {
        const Vec<Dim, Real> xw = wall.position(w);
        Real sum_w = 0, sum_rg = 0;
        Tensor sum_s{};
        Vec<Dim, Real> sum_v{};
        soil_cells.for_each_range(xw, [&](std::size_t b, std::size_t e) {
            for (std::size_t j = b; j < e; ++j) {
                Vec<Dim, Real> r;
                for (int d = 0; d < Dim; ++d)
                    r[d] = xw[d] - soil.x[d][j];
                const Real r2 = norm2(r);
                if (r2 >= support2) continue;
                const Real wk = kernel.W(std::sqrt(r2));
                sum_w += wk;
                sum_s += wk * stress[j];
                Vec<Dim, Real> body = gravity; // per unit mass: g + the pore fluid's interaction acceleration
                if (external)
                    for (int d = 0; d < Dim; ++d)
                        body[d] += external_a[d][j];
                sum_rg += soil.rho[j] * dot(body, r) * wk;
                for (int d = 0; d < Dim; ++d)
                    sum_v[d] += soil.v[d][j] * wk;
            }
        });
        Vec<Dim, Real> vt{};
        Tensor sw{};
        if (sum_w > Real(0)) {
            sw = (Real(1) / sum_w) * (sum_s - Tensor::isotropic(sum_rg));
            for (int d = 0; d < Dim; ++d)
                vt[d] = sum_v[d] / sum_w;
        }
        const Vec<Dim, Real> n = soil_wall_normal(wall, w, condition.gate_id0);
        const bool floor = is_soil_floor(wall, w, condition.gate_id0);
        const bool frictional_floor = floor && condition.basal_tan > Real(0);
        Vec<Dim, Real> vw;
        for (int d = 0; d < Dim; ++d)
            vw[d] = wall.v[d][w];
        const bool slip = wall.id[w] >= condition.gate_id0 ? condition.gate_free_slip : condition.free_slip;
        if (slip || frictional_floor) {
            const Real vn = dot(vt, n), wn = dot(vw, n);
            for (int d = 0; d < Dim; ++d)
                ghost_v[d][w] = vt[d] - Real(2) * (vn - wn) * n[d];
            const Real cap = condition.basal_tan * std::abs(sw.yy);
            sw.xy = frictional_floor ? std::clamp(sw.xy, -cap, cap) : -sw.xy;
        } else {
            for (int d = 0; d < Dim; ++d)
                ghost_v[d][w] = Real(2) * vw[d] - vt[d];
        }
        wall_stress[w] = sw;
    }
}

} // namespace granval::sph
