#pragma once
// Rate-dependent critical state of a granular suspension (an option, off by default; not in the model of
// Wang et al. 2017): the friction and the critical solid fraction depend on the viscous number
//     I_v = eta_f gamma_dot / p'                                            (Boyer et al. 2011, Eq. 1)
// of the pore fluid's viscosity eta_f, the shear rate gamma_dot and the effective pressure p' > 0, through
//     mu(I_v)     = mu_s + (mu_2 - mu_1) / (1 + I_0 / I_v) + I_v + (5/2) phi_m I_v^(1/2)     (Eq. 4)
//     phi_eq(I_v) = phi_eq / (1 + I_v^(1/2))                                                 (Eq. 5)
// Boyer, Guazzelli & Pouliquen 2011, Phys. Rev. Lett. 107, 188301 (doi:10.1103/PhysRevLett.107.188301),
// fitted on pressure-imposed shear of 0.58-0.68 mm PMMA and 1.1 mm polystyrene beads in viscous fluids: mu_1
// = 0.32, mu_2 = 0.7, I_0 = 0.005, phi_m = 0.585. Pailha & Pouliquen 2009 (J. Fluid Mech. 633, 115), the
// source of the seed paper's dilatancy law (dilatancy.hpp), write the same dependence of phi_eq on the
// viscous number.
//
// Here the static limits are the case's: mu_s = tan(soil.friction_angle) stands for Boyer's mu_1 and phi_eq
// for phi_m, so that at I_v -> 0 (a dry skeleton, eta_f = 0, or a column at rest) the law IS the paper's
// Drucker-Prager friction and critical state, and only the rate terms are added. The dilatancy of Eq. (10) of
// Wang et al. then reads tan(psi) = K3 (phi - phi_eq(I_v)). gamma_dot is the engineering shear rate
// 2 sqrt(J2(D)) (v_x = g y gives g, as in Boyer's plane shear), twice the equivalent_shear_rate of Eq. (8).
#include "granval/sph/models/stress.hpp"
#include "granval/sph/models/validation.hpp"

#include <algorithm>
#include <cmath>

namespace granval::sph {

/// none: the paper's rate-independent skeleton; viscous_number: friction and phi_eq depend on I_v (this
/// model; not in the paper's).
enum class RateDependence { none, viscous_number };

template <class Real>
struct ViscousRheology {
    Real delta_mu;  ///< mu_2 - mu_1 (Boyer et al. 2011: 0.38)
    Real i0;        ///< I_0 (Boyer et al. 2011: 0.005)
    Real viscosity; ///< eta_f, Pa s, of the pore fluid; 0: a dry skeleton, I_v = 0
    Real i_v_max;   ///< cap of I_v where p' -> 0 (the free surface); the law is fitted up to I_v ~ 0.5

    [[nodiscard]] static ViscousRheology from(Real delta_mu, Real i0, Real viscosity,
                                              Real i_v_max = Real(1)) {
        const ViscousRheology m{delta_mu, i0, viscosity, i_v_max};
        m.validate();
        return m;
    }
    void validate() const {
        detail::require_non_negative("soil.rheology_delta_mu", double(delta_mu), "");
        detail::require(i0 > Real(0), "soil.rheology_i0", double(i0), "", "(0, inf)");
        detail::require_non_negative("fluid.dynamic_viscosity", double(viscosity), "Pa s");
    }

    /// I_v = eta_f gamma_dot / p', in [0, i_v_max]; p' <= 0 (no contact pressure) gives i_v_max where the
    /// skeleton shears and 0 where it does not.
    [[nodiscard]] Real viscous_number(Real shear_rate, Real pressure) const {
        const Real num = viscosity * shear_rate;
        if (!(num > Real(0))) return Real(0);
        if (!(pressure > Real(0)) || num >= i_v_max * pressure) return i_v_max;
        return num / pressure;
    }
    /// I_v of a particle from its strain rate D and its effective stress (tension positive).
    [[nodiscard]] Real viscous_number(const SymTensor<2, Real>& strain_rate,
                                      const SymTensor<2, Real>& stress) const {
        return viscous_number(Real(2) * std::sqrt(second_deviatoric_invariant(strain_rate)),
                              mean_pressure(stress));
    }
    /// mu(I_v) - mu_s: the rate part of the friction coefficient (Eq. 4 less its static limit), phi_m the
    /// static critical fraction.
    [[nodiscard]] Real friction_increase(Real i_v, Real phi_m) const {
        if (!(i_v > Real(0))) return Real(0);
        return delta_mu / (Real(1) + i0 / i_v) + i_v + Real(2.5) * phi_m * std::sqrt(i_v);
    }
    /// The friction angle (rad) at I_v: atan(tan(theta_s) + mu(I_v) - mu_s).
    [[nodiscard]] Real friction_angle(Real static_angle, Real i_v, Real phi_m) const {
        return std::atan(std::tan(static_angle) + friction_increase(i_v, phi_m));
    }
    /// phi_eq(I_v) of Eq. (5).
    [[nodiscard]] static Real critical_fraction(Real phi_eq_static, Real i_v) {
        return phi_eq_static / (Real(1) + std::sqrt(std::max(i_v, Real(0))));
    }
};

} // namespace granval::sph
