#pragma once
// Critical-state dilatancy of Pailha & Pouliquen 2009, J. Fluid Mech. 633, 115
// (doi:10.1017/S0022112009007460), as used by Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307, Eqs.
// (8)-(11):
//     tan(psi) = K3 (phi_s - phi_eq)                        Eq. (10)
//     friction angle in the yield function: theta + psi     Eq. (11) (dense, psi > 0: stronger)
//     (1/phi_s) d phi_s / dt = -tan(psi) gamma_dot           Eq. (8)
// The flow rule (plastic potential, Eq. 3) takes psi itself. K3 = 0 switches the model off (psi = 0, phi_s
// constant). Solid fraction phi_s is dimensionless, rates in 1/s.
#include "granval/sph/models/flow_angles.hpp"
#include "granval/sph/models/stress.hpp"
#include "granval/sph/models/validation.hpp"

#include <algorithm>
#include <cmath>

namespace granval::sph {

/// The dilatancy angle: fixed (soil.dilatancy_angle) or that of the critical state (CriticalStateDilatancy).
enum class DilatancyModel { fixed, critical_state };
/// The phi of Eq. (10): the dilatancy state of Eq. (8), or the skeleton's packing rho / rho~_s.
enum class DilatancyFraction { state, packing };

/// The shear rate of Eq. (8) as the authors' code takes it: gamma_dot = sqrt(e:e / 2), e the deviator of the
/// strain rate = sqrt(J2) of the strain rate. The deviator is the plane-strain 3D one (e_zz = -tr/3), the
/// same as the stress invariants of the yield function use: an in-plane isotropic compression is a real
/// distortion of the 3D skeleton when e_zz = 0. In plane shear (v_x = g y) this gives g / 2, half the
/// engineering shear rate of Pailha & Pouliquen's plane shear.
template <class Real>
[[nodiscard]] Real equivalent_shear_rate(const SymTensor<2, Real>& strain_rate) {
    return std::sqrt(second_deviatoric_invariant(strain_rate));
}

/// Case-file check of an initial solid fraction: 0 < phi_s < 1.
inline void validate_initial_solid_fraction(double phi) {
    detail::require_between("soil.initial_solid_fraction", phi, 0.0, 1.0, "");
}

template <class Real>
struct CriticalStateDilatancy {
    Real phi_eq; ///< steady-state (critical) solid fraction, Table I: 0.58
    Real k3;     ///< K3 of Eq. (10), Table I: 4.0; 0 switches dilatancy off

    [[nodiscard]] static CriticalStateDilatancy from(Real phi_eq, Real k3) {
        const CriticalStateDilatancy m{phi_eq, k3};
        m.validate();
        return m;
    }
    void validate() const {
        detail::require_between("dilatancy.phi_eq", double(phi_eq), 0.0, 1.0, "");
        detail::require_non_negative("dilatancy.k3", double(k3), "");
    }

    /// Eq. (10).
    [[nodiscard]] constexpr Real tan_dilatancy(Real phi) const { return k3 * (phi - phi_eq); }
    /// The phi of Eq. (10) read from a skeleton's packing rho / rho~_s (soil.dilatancy_fraction = packing,
    /// docs/models.md sec. 3), bounded to the range Eq. (8)'s phi keeps: between the initial packing phi_0
    /// and phi_eq (a particle thinned at the tension cut-off reads as the loosest packing).
    [[nodiscard]] constexpr Real bounded_packing(Real packing, Real phi_0) const {
        return std::clamp(packing, std::min(phi_0, phi_eq), std::max(phi_0, phi_eq));
    }
    /// psi (rad) from Eq. (10).
    [[nodiscard]] Real dilatancy_angle(Real phi) const { return std::atan(tan_dilatancy(phi)); }
    /// The angles of this particle for the Drucker-Prager update: theta + psi in the yield function (Eq. 11),
    /// psi in the plastic potential (Eq. 3). theta in rad.
    [[nodiscard]] FlowAngles<Real> angles(Real phi, Real friction_angle) const {
        const Real psi = dilatancy_angle(phi);
        return {friction_angle + psi, psi};
    }

    /// Eq. (8) with Eq. (10) over one step: d phi / d gamma = -K3 phi (phi - phi_eq), gamma = gamma_dot t, is
    /// logistic in phi and is integrated exactly for gamma_dot frozen over the step:
    ///     phi(dt) = phi_eq phi / ((1 - q) phi + q phi_eq),   q = exp(-K3 phi_eq gamma_dot dt).
    /// The denominator is a convex combination of phi and phi_eq, so phi relaxes monotonically towards
    /// phi_eq and never passes it, for any dt (the clamp only removes round-off). gamma_dot >= 0 (1/s).
    [[nodiscard]] Real evolve(Real phi, Real shear_rate, Real dt) const {
        if (k3 == Real(0)) return phi;
        const Real q = std::exp(-k3 * phi_eq * shear_rate * dt);
        const Real next = phi_eq * phi / ((Real(1) - q) * phi + q * phi_eq);
        return std::clamp(next, std::min(phi, phi_eq), std::max(phi, phi_eq));
    }
};

} // namespace granval::sph
