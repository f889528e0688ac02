#pragma once
// Interphase drag between the grains (s) and the pore fluid (l) of the two-fluid mixture of Wang, Wang, Peng
// & Meng 2017, Phys. Fluids 29, 103307: the Darcy part of the interaction force, Eq. (13),
//     f_s = ... + C_d (v_l - v_s),  f_l = -f_s   (force per unit volume on the solid from the fluid, N/m^3)
// with C_d from Darcy's law, Eq. (14), and the hydraulic conductivity k given or from Kozeny-Carman, Eq.
// (15). The buoyancy part -phi_s grad p of Eq. (13) is not here: it needs the SPH pressure gradient.
#include "granval/sph/models/validation.hpp"
#include "granval/sph/base/vec.hpp"

#include <cmath>

namespace granval::sph {

/// Eq. (15): intrinsic permeability K_p = alpha d^2, alpha = (1 - phi_s)^3 / (150 phi_s^2) (m^2).
template <class Real>
[[nodiscard]] constexpr Real kozeny_carman_permeability(Real solid_fraction, Real grain_diameter) {
    const Real porosity = Real(1) - solid_fraction;
    return porosity * porosity * porosity / (Real(150) * solid_fraction * solid_fraction) * grain_diameter *
           grain_diameter;
}

/// Eq. (15): hydraulic conductivity k = K_p rho~_l g / mu (m/s); rho~_l the true fluid density (kg/m^3), mu
/// its dynamic viscosity (Pa s). Table I values (d = 300 um, rho~_l = 1000, g = 9.81, mu = 1e-3) give
/// 1.77e-3 m/s at phi_s = 0.55 and 1.05e-3 m/s at 0.60, not the paper's 5e-4 m/s (tests/sph_models).
template <class Real>
[[nodiscard]] constexpr Real kozeny_carman_conductivity(Real solid_fraction, Real grain_diameter,
                                                        Real fluid_density, Real viscosity, Real gravity) {
    return kozeny_carman_permeability(solid_fraction, grain_diameter) * fluid_density * gravity / viscosity;
}

template <class Real>
struct DarcyDrag {
    Real hydraulic_conductivity; ///< k, m/s (Table I: 5e-4 water, 5e-5 glycerine solution)

    [[nodiscard]] static DarcyDrag from(Real k) {
        const DarcyDrag m{k};
        m.validate();
        return m;
    }
    void validate() const {
        detail::require_positive("fluid.hydraulic_conductivity", double(hydraulic_conductivity), "m/s");
    }

    /// Eq. (14): C_d = phi_l gamma_w / k with gamma_w = rho_l g the specific weight of the PARTIAL density
    /// rho_l = phi_l rho~_l, so C_d = phi_l^2 rho~_l g / k (kg m^-3 s^-1).
    [[nodiscard]] constexpr Real coefficient(Real fluid_fraction, Real fluid_density, Real gravity) const {
        return fluid_fraction * fluid_fraction * fluid_density * gravity / hydraulic_conductivity;
    }
};

/// Time scale on which drag alone equalises the phase velocities: 1 / (C_d (1/rho_s + 1/rho_l)) (s), rho the
/// partial densities. An explicit drag term needs dt well below it; relax_relative_velocity() does not.
template <class Real>
[[nodiscard]] constexpr Real drag_relaxation_time(Real solid_density, Real fluid_density,
                                                  Real drag_coefficient) {
    return Real(1) / (drag_coefficient * (Real(1) / solid_density + Real(1) / fluid_density));
}

/// Below this argument relaxed_fraction() sums its series instead of calling expm1.
template <class Real>
inline constexpr Real kRelaxedSeriesBound = Real(0.5);

/// 1 - exp(-x) for 0 <= x <= kRelaxedSeriesBound: the Taylor series x - x^2/2! + x^3/3! - ... in nested
/// (Horner) form, x (1 - x/2 (1 - x/3 (1 - ... (1 - x/n)))), with n terms so that the first one left out,
/// x^(n+1)/(n+1)!, is below a quarter of an ulp of the sum at x = 0.5 (the series alternates, so that
/// bounds the truncation): n = 9 in float, 15 in double. Each level multiplies the rounding error of the
/// levels inside it by x/k <= 1/4, so the result is within 2 ulp of -expm1(-x) (tests/sph_models), and it
/// holds no library call: a pair loop vectorises over it (pairwise_drag.hpp).
template <class Real>
[[nodiscard]] constexpr Real relaxed_fraction_series(Real x) {
    constexpr int terms = sizeof(Real) <= 4 ? 9 : 15;
    Real t = Real(1);
    for (int k = terms; k >= 2; --k)
        t = Real(1) - x * (Real(1) / Real(k)) * t;
    return x * t;
}

/// 1 - exp(-x) = -expm1(-x) for x >= 0: the fraction of the relative velocity the drag removes over a step
/// dt = x tau. In [0, 1] for every x >= 0, so the exchange never overshoots.
template <class Real>
[[nodiscard]] Real relaxed_fraction(Real x) {
    return x <= kRelaxedSeriesBound<Real> ? relaxed_fraction_series(x) : -std::expm1(-x);
}

/// The drag step of one solid/fluid pair: velocity changes of each phase and the momentum given to the solid.
template <int Dim, class Real>
struct DragExchange {
    Vec<Dim, Real> solid_velocity_change; ///< m/s
    Vec<Dim, Real> fluid_velocity_change; ///< m/s
    Vec<Dim, Real> momentum_to_solid; ///< kg m^-2 s^-1 (per unit mixture volume); the fluid loses the same
};

/// Drag alone over dt, solved exactly: rho_s dv_s/dt = C_d (v_l - v_s), rho_l dv_l/dt = -C_d (v_l - v_s)
/// keep rho_s v_s + rho_l v_l fixed and make w = v_l - v_s decay as exp(-C_d (1/rho_s + 1/rho_l) dt).
/// The momentum given to the solid is J = m* w (1 - exp(-dt/tau)), m* = rho_s rho_l / (rho_s + rho_l),
/// applied as +J/rho_s and -J/rho_l, so the momentum changes are equal and opposite to round-off, and for
/// dt >> tau the relative velocity goes to zero without changing sign: unconditionally stable. rho are the
/// partial densities phi rho~ (kg/m^3); C_d from DarcyDrag::coefficient(); to be used as a split step
/// beside the other forces.
template <int Dim, class Real>
[[nodiscard]] DragExchange<Dim, Real>
relax_relative_velocity(const Vec<Dim, Real>& solid_velocity, const Vec<Dim, Real>& fluid_velocity,
                        Real solid_density, Real fluid_density, Real drag_coefficient, Real dt) {
    const Real relaxed =
        relaxed_fraction(dt / drag_relaxation_time(solid_density, fluid_density, drag_coefficient));
    const Real reduced_density = solid_density * fluid_density / (solid_density + fluid_density);
    const Vec<Dim, Real> J = (reduced_density * relaxed) * (fluid_velocity - solid_velocity);
    return {J * (Real(1) / solid_density), J * (Real(-1) / fluid_density), J};
}

} // namespace granval::sph
