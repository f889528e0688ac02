#pragma once
// Tait equation of state for weakly compressible SPH: p = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma.
// Monaghan (1994), J. Comput. Phys. 110, 399, Eq. (3.1); Batchelor (1967). For the mixture (Wang et al.
// 2017; docs/models.md sec. 5) it acts on the intrinsic water density rho_l / phi_l.
#include <cmath>

namespace granval::sph {

template <class Real>
struct TaitEquationOfState {
    Real reference_density; ///< rho0, kg/m^3
    Real sound_speed;       ///< c0, m/s (numerical, >= 10 x the largest flow speed)
    Real gamma = Real(7);

    [[nodiscard]] constexpr Real stiffness() const { return sound_speed * sound_speed * reference_density / gamma; }
    [[nodiscard]] Real pressure(Real rho) const {
        const Real x = rho / reference_density;
        if (gamma == Real(7)) { // every case's exponent: three products instead of a pow (2-3 % of a step)
            const Real x2 = x * x, x3 = x2 * x;
            return stiffness() * (x3 * x3 * x - Real(1));
        }
        return stiffness() * (std::pow(x, gamma) - Real(1));
    }
    /// Inverse: the density at which the pressure is p (wall particles, hydrostatic initialisation).
    [[nodiscard]] Real density(Real p) const {
        const Real base = p / stiffness() + Real(1);
        return reference_density * std::pow(base > Real(0) ? base : Real(0), Real(1) / gamma);
    }
    /// Speed of sound at density rho: c^2 = dp/drho = c0^2 (rho/rho0)^(gamma - 1).
    [[nodiscard]] Real local_sound_speed(Real rho) const {
        return sound_speed * std::pow(rho / reference_density, Real(0.5) * (gamma - Real(1)));
    }
};

} // namespace granval::sph
