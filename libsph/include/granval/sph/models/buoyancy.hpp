#pragma once
// Buoyancy of the grains in their pore water: the first term of the interaction force of Wang, Wang, Peng &
// Meng 2017, Phys. Fluids 29, 103307, Eq. (13),
//     f_s = -phi_s grad p + ...        (N/m^3, on the solid, per unit mixture volume)
// With the soil's partial density rho_s = phi_s rho~_s it is the acceleration  -grad p / rho~_s  of a soil
// particle, whatever its phi_s. The pore-pressure gradient at a soil particle is the gradient of the
// weighted least-squares LINEAR fit of the surrounding water pressures (weights V_j W_ij; moving least
// squares of first order, e.g. Dilts 1999, Int. J. Numer. Meth. Eng. 44, 1115):
//     minimise sum_j V_j W_ij (p_j - a - b . (x_j - x_i))^2   ->  grad p_i = b,  p_i = a
// It reproduces every linear pressure field exactly, so a column in hydrostatic water (p = p0 + rho~_l g.x,
// the wall particles carrying the Adami extrapolation of the same field) feels exactly its buoyant weight
// (rho~_s - rho~_l) g per unit grain volume, next to walls and at the column's surface alike
// (tests/sph/test_two_fluid_solver.cpp). The plain SPH difference form sum_j V_j (p_j - p_i) grad W_ij of the
// authors' code is exact only where the kernel's first moment is, i.e. not within a support of a wall or a
// free surface.
// The fluid's reaction (+phi_s grad p) is part of the fluid's own momentum equation, which then reads
// rho_l dv_l/dt = -phi_l grad p + ..., i.e. dv_l/dt = -grad p / rho~_l (two_fluid_solver.hpp).
#include "granval/sph/base/vec.hpp"

#include <cmath>

namespace granval::sph {

/// Accumulates the weighted linear fit of a scalar field around a point x_i.
template <class Real>
struct LinearFit2 {
    // Normal equations of [a, b_x, b_y]: symmetric 3 x 3 moment matrix and right-hand side, in double for the
    // cancellation in the determinant (moments of (x_j - x_i) are O(h^2) against the O(1) zeroth moment).
    double m00 = 0, m01 = 0, m02 = 0, m11 = 0, m12 = 0, m22 = 0;
    double r0 = 0, r1 = 0, r2 = 0;

    /// One sample: weight w, offset d = x_j - x_i (m), value f.
    void add(Real w, Real dx, Real dy, Real f) {
        const double W = w, X = dx, Y = dy, F = f;
        m00 += W;
        m01 += W * X;
        m02 += W * Y;
        m11 += W * X * X;
        m12 += W * X * Y;
        m22 += W * Y * Y;
        r0 += W * F;
        r1 += W * X * F;
        r2 += W * Y * F;
    }

    struct Result {
        bool ok = false;         ///< false: too few or collinear samples (the caller falls back)
        Real value = 0;          ///< a: the field at x_i
        Vec<2, Real> gradient{}; ///< b
    };

    /// Solves the normal equations (Cramer's rule); `min_rel_det` rejects near-singular neighbourhoods.
    [[nodiscard]] Result solve(double min_rel_det = 1e-10) const {
        const double c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
        const double det = m00 * c00 + m01 * c01 + m02 * c02;
        // Scale: m00 * (second moments)^2; below this the offsets do not span the plane.
        const double scale = m00 * (m11 + m22) * (m11 + m22);
        if (!(scale > 0) || std::abs(det) < min_rel_det * scale) return {};
        const double c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12, c22 = m00 * m11 - m01 * m01;
        const double inv = 1.0 / det;
        Result out;
        out.ok = true;
        out.value = static_cast<Real>((c00 * r0 + c01 * r1 + c02 * r2) * inv);
        out.gradient = {{static_cast<Real>((c01 * r0 + c11 * r1 + c12 * r2) * inv),
                         static_cast<Real>((c02 * r0 + c12 * r1 + c22 * r2) * inv)}};
        return out;
    }
};

/// Eq. (13), first term, per unit soil mass: -grad p / rho~_s (m/s^2).
template <class Real>
[[nodiscard]] constexpr Vec<2, Real> buoyancy_acceleration(const Vec<2, Real>& pore_pressure_gradient,
                                                           Real grain_density) {
    return pore_pressure_gradient * (Real(-1) / grain_density);
}

} // namespace granval::sph
