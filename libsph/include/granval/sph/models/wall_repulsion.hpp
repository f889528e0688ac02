#pragma once
// Short-range repulsion of the tank walls on the pore water of a submerged column: the Lennard-Jones boundary
// force of Monaghan (1994), J. Comput. Phys. 110, 399, Sec. 4, acting on water particle i from each wall
// particle w closer than r0,
//     a_iw = D ((r0/r)^12 - (r0/r)^4) x_iw / r^2   for r = |x_iw| < r0, else 0      (m/s^2, away from w)
// with D = 5 g H as Monaghan (g gravity, H the water depth) and r0 = 0.8 dx.
//
// Why the pore water needs it and single-phase water does not. Adami walls (wall_boundary.hpp) resist only
// through pressure: a particle approaching a wall is compressed by the wall terms of the continuity equation
// and its pressure pushes it back. The Darcy drag (Eq. 13 of the seed paper) drives the pore water with the
// grains, and at the foot of a collapsing column the grains move down onto the floor at 5-10 mm/s while the
// lowest soil layer stays at dx/2 above it; the water dragged below that layer sees less soil around it, so
// its phi_l rises (0.46 -> 0.75) and its intrinsic density rho / phi_l and pressure FALL as it approaches the
// wall. At dx = 2.5 mm such particles sank 4 mm into the floor and the left wall (water_loose, 0.13 s after
// the release), where their pressure went to -3 kPa and beyond. Grains
// and water at rest are untouched: in the lattice the nearest wall particle is dx away, and a flowing
// particle must come within 0.3 dx of the wall surface before it feels the force.
#include <algorithm>

namespace granval::sph {

template <class Real>
struct WallRepulsion {
    Real strength = 0; ///< D, m^2/s^2; 0 = off
    Real range = 0;    ///< r0, m

    /// D = scale g H (Monaghan: scale = 5) acting within 0.8 dx.
    static WallRepulsion monaghan(double scale, double gravity, double water_depth, double dx) {
        return {static_cast<Real>(scale * gravity * water_depth), static_cast<Real>(0.8 * dx)};
    }

    /// The factor a_iw / x_iw for inv_r2 = 1 / r^2 (a regularised 1 / (r^2 + eta^2) is fine: it only
    /// bounds the force as r -> 0); 0 beyond r0. Branch-free, for the pair loops' simd lanes.
    [[nodiscard]] Real factor(Real inv_r2) const {
        const Real q2 = range * range * inv_r2;
        const Real q4 = q2 * q2;
        return strength * std::max(Real(0), q4 * q4 * q4 - q4) * inv_r2;
    }
};

} // namespace granval::sph
