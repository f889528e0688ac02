#pragma once
// The constitutive law of the granular skeleton, as one type that the soil solver is given (soil_solver.hpp).
// A law owns its per-particle state variables and computes the stress from the velocity gradient; the solver
// owns the kinematics and the pair loops (the shape of the material interface of CB-Geo mpm, Kumar et al.
// 2019, include/materials/material.h). The requirements are the concept ConstitutiveLaw below.
//
// DruckerPragerSkeleton is the law of Wang, Wang, Peng & Meng 2017 (Phys. Fluids 29, 103307):
//   - elastic-perfectly plastic Drucker-Prager on the Jaumann stress rate with a non-associated flow rule,
//     Eqs. (1)-(7), with Bui et al. 2008's return mapping and tension cut-off (drucker_prager.hpp);
//   - the dilatancy angle fixed (soil.dilatancy_model = fixed) or that of the critical state: psi from the
//     solid fraction by Eq. (10), theta + psi in the yield function by Eq. (11), the solid fraction relaxing
//     towards phi_eq with the plastic shear rate by Eq. (8) (dilatancy.hpp);
//   - optionally (soil.rate_dependence = viscous_number; not in the paper's model) the friction and phi_eq at
//     the particle's viscous number I_v (viscous_rheology.hpp).
// Its state is SoilState (models/soil_state.hpp): the effective stress, the accumulated plastic shear strain
// and the dilatancy state phi of Eq. (8).
#include "granval/sph/models/dilatancy.hpp"
#include "granval/sph/models/drucker_prager.hpp"
#include "granval/sph/models/flow_angles.hpp"
#include "granval/sph/models/soil_state.hpp"
#include "granval/sph/models/stress.hpp"
#include "granval/sph/models/viscous_rheology.hpp"

#include <algorithm>
#include <concepts>
#include <cstddef>

namespace granval::sph {

/// What the soil solver needs of a constitutive law: its per-particle state, the state of a particle at rest,
/// one stress step per particle, the elastic wave speed for the time step, the state at release and the phi
/// of Eq. (10). The state is SoilState (stress, plastic strain, dilatancy state): the solver reorders, saves
/// and restores it through SoilState's field lists, and the pore water reads its stress and solid fraction; a
/// law with more state variables adds them there, where every one of those uses picks them up.
template <class Law, class Real>
concept ConstitutiveLaw = std::same_as<typename Law::State, SoilState<Real>> &&
    requires(const Law law, typename Law::State& state, std::size_t i, const VelocityGradient<2, Real>& L,
             Real value) {
    { law.elastic_wave_speed(value) } -> std::convertible_to<Real>;
    law.append_at_rest(state, value, value);
    law.compute_stress(state, i, L, value, value);
    law.reset_history(state);
    { law.dilatancy_fraction(state, i, value) } -> std::convertible_to<Real>;
};

template <class Real>
class DruckerPragerSkeleton {
public:
    using State = SoilState<Real>;
    using Tensor = SymTensor<2, Real>;

    /// The law's parameters (solvers/parameters.hpp converts a case's SoilParameters into them).
    struct Input {
        typename DruckerPrager<Real>::Input yield; ///< E, nu, theta, psi (rad), c, the plastic potential
        DilatancyModel dilatancy_model = DilatancyModel::fixed;
        DilatancyFraction dilatancy_fraction = DilatancyFraction::state;
        Real equilibrium_solid_fraction{}, k3{}; ///< phi_eq and K3 of Eq. (10)
        RateDependence rate_dependence = RateDependence::none;
        Real rheology_delta_mu{}, rheology_i0{}, pore_viscosity{}; ///< -, -, Pa s (viscous_rheology.hpp)
        Real initial_packing{};                                    ///< phi_0
        Real inverse_grain_density{};                              ///< 1 / rho~_s, m^3/kg
    };

    /// Throws granval::Error naming the case-file key of a value outside its range.
    explicit DruckerPragerSkeleton(const Input& in)
        : model_(DruckerPrager<Real>::from(in.yield)),
          dilatancy_(CriticalStateDilatancy<Real>::from(in.equilibrium_solid_fraction, in.k3)),
          rheology_(ViscousRheology<Real>::from(in.rheology_delta_mu, in.rheology_i0, in.pore_viscosity)),
          critical_state_(in.dilatancy_model == DilatancyModel::critical_state),
          rate_dependent_(in.rate_dependence == RateDependence::viscous_number),
          packing_dilatancy_(in.dilatancy_fraction == DilatancyFraction::packing),
          initial_packing_(in.initial_packing), inv_grain_density_(in.inverse_grain_density) {}

    /// P-wave speed sqrt((K + 4G/3) / rho) at bulk density rho (m/s).
    [[nodiscard]] Real elastic_wave_speed(Real bulk_density) const {
        return model_.elastic_wave_speed(bulk_density);
    }
    /// theta, rad: the static friction angle.
    [[nodiscard]] Real friction_angle() const { return model_.friction_angle; }
    [[nodiscard]] const DruckerPrager<Real>& yield_model() const { return model_; }

    /// Appends a particle at rest at `depth` below the column top under a column of unit weight
    /// `unit_weight` (N/m^3): the K0 state regularised onto the cone (it lies outside it for theta = 25 deg,
    /// docs/models.md), no plastic strain, the initial packing.
    void append_at_rest(State& state, Real depth, Real unit_weight) const {
        const Tensor geo = model_.geostatic_stress(depth, unit_weight);
        state.append(model_.regularise(geo, model_.friction_angle).stress, Real(0), initial_packing_);
    }

    /// The phi of Eq. (10) for particle i of apparent density rho: the state of Eq. (8), or its packing
    /// rho / rho~_s (soil.dilatancy_fraction).
    [[nodiscard]] Real dilatancy_fraction(const State& state, std::size_t i, Real rho) const {
        return packing_dilatancy_ ? dilatancy_.bounded_packing(rho * inv_grain_density_, initial_packing_)
                                  : state.solid_fraction[i];
    }

    /// One step dt of particle i (apparent density rho) under velocity gradient L: the stress, the plastic
    /// strain and, for the critical state, the solid fraction of Eq. (8).
    void compute_stress(State& state, std::size_t i, const VelocityGradient<2, Real>& L, Real rho,
                        Real dt) const {
        // Critical state: this particle's psi from its phi (Eq. 10), theta + psi in the yield function
        // (Eq. 11), then phi relaxes towards phi_eq with the shear of the step (Eq. 8). With the rate
        // option, theta and phi_eq are those at this particle's viscous number (viscous_rheology.hpp).
        CriticalStateDilatancy<Real> dilatancy = dilatancy_;
        Real theta = model_.friction_angle;
        if (rate_dependent_) {
            const Real iv = rheology_.viscous_number(strain_rate(L), state.stress[i]);
            theta = rheology_.friction_angle(theta, iv, dilatancy_.phi_eq);
            dilatancy.phi_eq = ViscousRheology<Real>::critical_fraction(dilatancy_.phi_eq, iv);
        }
        const FlowAngles<Real> angles = critical_state_
                                            ? dilatancy.angles(dilatancy_fraction(state, i, rho), theta)
                                            : FlowAngles<Real>{theta, model_.dilatancy_angle};
        const StressUpdate<Real> u = model_.update(state.stress[i], L, dt, angles);
        state.stress[i] = u.stress;
        state.plastic_strain[i] += u.plastic_shear_strain;
        if (critical_state_)
            state.solid_fraction[i] =
                dilatancy.evolve(state.solid_fraction[i], u.plastic_shear_strain / dt, dt);
    }

    /// Plastic strain back to 0 and the solid fraction to the initial packing: what the settling before the
    /// release did to them is not part of the collapse.
    void reset_history(State& state) const {
        std::fill(state.plastic_strain.begin(), state.plastic_strain.end(), Real(0));
        std::fill(state.solid_fraction.begin(), state.solid_fraction.end(), initial_packing_);
    }

private:
    DruckerPrager<Real> model_;
    CriticalStateDilatancy<Real> dilatancy_;
    ViscousRheology<Real> rheology_; ///< mu(I_v), phi_eq(I_v)
    bool critical_state_;
    bool rate_dependent_;    ///< soil.rate_dependence = viscous_number
    bool packing_dilatancy_; ///< psi from the packing rho / rho~_s, not from the state of Eq. (8)
    Real initial_packing_, inv_grain_density_;
};

} // namespace granval::sph
