#pragma once
// Friction of a tank's two side walls (the glass panes in front of and behind the model's plane) on a
// plane-strain granular skeleton. A plane-strain model has no side walls; a laboratory channel of width W
// does, and where W is comparable with the flow's depth their Coulomb friction is as large as the base's
// (Taberlet, Richard, Valance, Losert, Pasini, Jenkins & Delannay 2003, Phys. Rev. Lett. 91, 264301: the
// parameter is W / h, not W / d; Jop, Forterre & Pouliquen 2005, J. Fluid Mech. 541, 167: the side-wall term
// of the depth-averaged momentum balance). Each wall carries the out-of-plane effective normal stress
// sigma'_zz of the grains against it and resists their slip with kinetic Coulomb friction tan(delta_w). The
// force per unit volume of a slice of width W is 2 tan(delta_w) |sigma'_zz| / W against the slip, so the
// acceleration of a soil particle of apparent density rho moving at v (in the plane) is
//     a_w = -(2 tan(delta_w) / W) max(-sigma'_zz, 0) / rho  v / |v|,
// taken no larger than |v| / dt so that it cannot reverse the slip within a step (as the floor's Coulomb
// friction, soil_wall_boundary.hpp). The skeleton's stress is the effective one in a submerged column (the
// pore pressure presses the grains and the glass alike), tension positive; a particle at the tension cut-off
// (sigma'_zz = 0) feels none.
//
// It is not in the seed paper's model (Wang et al. 2017 simulate plane strain; their tank is 10 cm wide for
// an 8 cm column), so it is an option, off by default (soil.side_wall_friction = 0): a sensitivity check of
// the comparison between a plane-strain model and a narrow-tank experiment (docs/models.md,
// docs/validation.md). Assumes a uniform sigma'_zz across the width (the depth-averaged reading of the
// references).

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granval::sph {

template <class Real>
struct SideWallFriction {
    Real coefficient = 0; ///< 2 tan(delta_w) / W, 1/m; 0 = off

    /// delta_w in radians, W the distance between the walls in m; off for delta_w = 0.
    [[nodiscard]] static SideWallFriction from(double friction_angle, double width) {
        if (!(friction_angle > 0.0) || !(width > 0.0)) return {};
        return {static_cast<Real>(2.0 * std::tan(friction_angle) / width)};
    }

    [[nodiscard]] bool active() const { return coefficient > Real(0); }

    /// The factor f with a_w = -f v: zero at rest, at most 1 / dt.
    [[nodiscard]] Real damping(Real vx, Real vy, Real sigma_zz, Real rho, Real dt) const {
        const Real speed = std::hypot(vx, vy);
        if (!(speed > Real(0)) || !(rho > Real(0))) return Real(0);
        const Real a = coefficient * std::max(-sigma_zz, Real(0)) / rho;
        const Real capped = dt > Real(0) ? std::min(a, speed / dt) : a;
        return capped / speed;
    }
};

} // namespace granval::sph
