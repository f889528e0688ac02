#pragma once
// Adaptive time step of explicit WCSPH: the smallest of the acoustic CFL, viscous diffusion and body-force
// limits (and, for the water solver, that of its density diffusion). Monaghan (1992), Annu. Rev. Astron.
// Astrophys. 30, 543; Morris, Fox & Zhu (1997), J. Comput. Phys. 136, 214, Eqs. (28)-(29). And the sub-steps
// of a stiff phase inside a soft one's step (the soil inside the pore water's, two_fluid_solver.hpp;
// docs/models.md "Soil sub-steps").
#include <algorithm>
#include <cmath>
#include <limits>

namespace granval::sph {

template <class Real>
struct TimeStepCriteria {
    Real cfl = Real(0.25);     ///< C in dt <= C h / (c0 + v_max)
    Real viscous = Real(0.125); ///< C in dt <= C h^2 / nu
    Real force = Real(0.25);   ///< C in dt <= C sqrt(h / |a|_max)

    struct Limits {
        Real acoustic, viscous, force;
        [[nodiscard]] Real min() const { return std::min({acoustic, viscous, force}); }
    };

    [[nodiscard]] Limits limits(Real h, Real sound_speed, Real max_speed, Real kinematic_viscosity,
                                Real max_acceleration) const {
        const Real inf = std::numeric_limits<Real>::infinity();
        return {cfl * h / (sound_speed + max_speed),
                kinematic_viscosity > Real(0) ? viscous * h * h / kinematic_viscosity : inf,
                max_acceleration > Real(0) ? force * std::sqrt(h / max_acceleration) : inf};
    }
};

/// The limit of the delta-SPH density diffusion in WaterSolver's second-order step, dt <= C h / (delta c0).
/// The diffusion relaxes density differences at a rate of about delta c0 / h per particle spacing; the step's
/// midpoint density rho_n + dt/2 drho_{n-1/2} extrapolates that rate from the last step, which, like any
/// two-step explicit method, is stable over half the range of forward Euler. The dam break at a/dx = 20 went
/// unstable at delta dt c0 / h = 0.175 and ran at 0.15 (delta = 0.7 and 0.6 at Courant number 0.25;
/// docs/validation.md "Order in time"); C = 0.1 keeps 1.5x from it. At the default delta = 0.1 the limit is
/// h / c0, four times the acoustic one, so it binds only for delta above 0.4.
template <class Real>
[[nodiscard]] Real density_diffusion_limit(Real h, Real sound_speed, Real delta) {
    constexpr Real kCourant = Real(0.1);
    return delta > Real(0) ? kCourant * h / (delta * sound_speed) : std::numeric_limits<Real>::infinity();
}

/// A step of a soft phase holding n sub-steps of dt / n of a stiff one.
template <class Real>
struct SubstepPlan {
    int n;   ///< sub-steps of the stiff phase, >= 1
    Real dt; ///< the soft phase's step, <= the target and <= n times the stiff phase's limit
};

/// The sub-steps of a stiff phase (limit stiff_dt, stiff_count particles whose step costs stiff_cost times a
/// soft one's per particle) inside a soft phase's step of at most target (soft_count particles): 1 when the
/// stiff limit is the longer; else floor(target / stiff_dt) (a step a little shorter than target) or one more
/// (the full target), whichever costs less per simulated second; at most cap. It depends on the state only
/// through the limits, so a run's steps are reproducible.
template <class Real>
[[nodiscard]] SubstepPlan<Real> plan_substeps(Real target, Real stiff_dt, int cap, double soft_count,
                                              double stiff_count, double stiff_cost) {
    if (!(stiff_dt > Real(0)) || !(target > stiff_dt)) return {1, std::min(target, stiff_dt)};
    const double ratio = static_cast<double>(target) / static_cast<double>(stiff_dt);
    int n = cap;
    if (ratio < cap) {
        const int fewer = static_cast<int>(std::floor(ratio)); // >= 1, < cap
        const double stiff = stiff_cost * stiff_count;
        const double cost_fewer = (soft_count + fewer * stiff) / (fewer * static_cast<double>(stiff_dt));
        const double cost_more = (soft_count + (fewer + 1) * stiff) / static_cast<double>(target);
        n = cost_fewer <= cost_more ? fewer : fewer + 1;
    }
    return {n, std::min(target, static_cast<Real>(n) * stiff_dt)};
}

} // namespace granval::sph
