#pragma once
// What each solver is given: small parameter structs in SI units, angles in radians, options as enums. They
// are built from a resolved case by solver_inputs() (io/case.hpp, case.cpp), the one place that converts the
// case file's units and names; the solvers keep these and nothing of the case file.
#include "granval/sph/models/dilatancy.hpp"
#include "granval/sph/models/drucker_prager.hpp"
#include "granval/sph/models/drucker_prager_skeleton.hpp"
#include "granval/sph/models/viscous_rheology.hpp"
#include "granval/sph/operators/wall_boundary.hpp"

#include <vector>

namespace granval::sph {

/// An axis-aligned region of the tank, m.
struct Block {
    double x0, x1, y0, y1; ///< m
    [[nodiscard]] bool empty() const { return !(x1 > x0 && y1 > y0); }
};

// The case's options as types (those of one model are declared with it: PlasticPotential, DilatancyModel,
// DilatancyFraction, RateDependence). Their names in the case file are read in one place, resolve_case
// (case.cpp); solvers and runners compare these, never strings.
enum class KernelKind { wendland_c2, cubic_spline };
enum class Precision { float64, float32 };
/// The solid fraction the pore water sees: the grains' real volume rho_s / rho~_s, or phi of Eq. (8).
enum class VolumeFraction { kinematic, dilatancy_state };
/// Whose porosity phi_l enters the drag coefficient C_d = phi_l^2 rho~_l g / k of a soil-water pair: the soil
/// particle's packing (grains, the default) or the water particle's fraction (water, the authors' code).
enum class DragPorosity { grains, water };
enum class GateRemoval { instant, lifted, kept };
/// The soil's condition at the gate: that of the tank walls (soil.wall_condition), a smooth or a rough gate.
enum class GateWallCondition { walls, free_slip, no_slip };

/// The tank, the particle lattice and gravity: what every solver of a case shares. Left wall at x = 0,
/// floor at y = 0.
struct TankParameters {
    double length = 0, height = 0; ///< m
    double width = 0;              ///< m, between the side walls out of the plane; 0 = plane strain
    double dx = 0;                 ///< m, initial particle spacing
    double smoothing_ratio = 0;    ///< h / dx
    int wall_layers = 0;           ///< layers of wall particles outside the tank
    double gravity = 9.81;         ///< m/s^2, along -y
};

/// The water (or pore water): its initial regions, the Tait equation of state and the WCSPH operators.
struct WaterParameters {
    std::vector<Block> blocks;       ///< regions initially filled with water
    double surface = 0;              ///< m, highest initial level (the wall repulsion's depth scale)
    double density = 1000;           ///< kg/m^3, rho~_0
    double dynamic_viscosity = 1e-3; ///< Pa s
    double sound_speed = 0;          ///< m/s, c0 of the Tait equation
    double eos_gamma = 7;            ///< -, the Tait exponent
    double density_diffusion = 0;    ///< -, delta of delta-SPH
    double artificial_viscosity = 0; ///< -, alpha of Monaghan's Pi_ij
    double cfl = 0.2;                ///< -, Courant number of the acoustic limit
    double wall_repulsion = 0;       ///< -, D / (g H) of the wall force (models/wall_repulsion.hpp)
    WallCondition wall_condition = WallCondition::NoSlip; ///< the velocity condition at walls
};

/// The gate that holds the column face until t = 0.
struct GateSpec {
    bool present = false;
    double x = 0;                               ///< m, soil-side face
    GateRemoval removal = GateRemoval::instant; ///< kept: never removed
    double lift_speed = 1.0;                    ///< m/s
    GateWallCondition wall_condition = GateWallCondition::walls;
};

/// The soil skeleton: its column, the Drucker-Prager law with its dilatancy (Wang et al. 2017 Eqs. 1-11),
/// the walls' friction and the numerics of its operators. Angles in radians.
struct SoilParameters {
    double column_length = 0, column_height = 0, column_x0 = 0; ///< m
    double density = 2500;                                      ///< kg/m^3, rho~_s of the grains
    double solid_fraction = 0.6;                                ///< -, phi_0 of the initial packing
    double youngs_modulus = 150e6;                              ///< Pa
    double poisson_ratio = 0.3;                                 ///< -
    double friction_angle = 0;                                  ///< rad, theta
    double dilatancy_angle = 0;                                 ///< rad, psi when fixed
    double cohesion = 0;                                        ///< Pa
    PlasticPotential plastic_potential = PlasticPotential::eq8;
    DilatancyModel dilatancy_model = DilatancyModel::fixed;
    DilatancyFraction dilatancy_fraction = DilatancyFraction::state;
    double equilibrium_solid_fraction = 0.58; ///< -, phi_eq of Eq. (10)
    double k3 = 4.0;                          ///< -, K3 of Eq. (10)
    RateDependence rate_dependence = RateDependence::none;
    double rheology_delta_mu = 0.38, rheology_i0 = 0.005; ///< mu_2 - mu_1 and I_0 of Boyer et al. 2011
    double pore_viscosity = 0;                            ///< Pa s, the pore fluid's, for I_v (0 when dry)
    double buoyant_fraction = 1; ///< 1 - rho~_l / rho~_s when submerged (the effective stress carries the
                                 ///< buoyant weight), else 1
    double artificial_viscosity = 0.1, artificial_stress = 0.3; ///< -, -
    WallCondition wall_condition = WallCondition::NoSlip;
    double basal_friction_coefficient = 0; ///< tan of soil.basal_friction for the wall stress; 0 = none
    double floor_friction_coefficient = 0; ///< mu of the floor's Coulomb friction on each particle; 0 = none
    double side_wall_friction = 0;         ///< rad, delta_w of the tank's side walls; 0 = none
    double cfl = 0.2;                      ///< -, Courant number on the P-wave speed
    GateSpec gate;
};

/// The skeleton law's parameters in the solver's precision.
template <class Real>
[[nodiscard]] typename DruckerPragerSkeleton<Real>::Input skeleton_law_input(const SoilParameters& p) {
    return {.yield = {static_cast<Real>(p.youngs_modulus), static_cast<Real>(p.poisson_ratio),
                      static_cast<Real>(p.friction_angle), static_cast<Real>(p.dilatancy_angle),
                      static_cast<Real>(p.cohesion), p.plastic_potential},
            .dilatancy_model = p.dilatancy_model,
            .dilatancy_fraction = p.dilatancy_fraction,
            .equilibrium_solid_fraction = static_cast<Real>(p.equilibrium_solid_fraction),
            .k3 = static_cast<Real>(p.k3),
            .rate_dependence = p.rate_dependence,
            .rheology_delta_mu = static_cast<Real>(p.rheology_delta_mu),
            .rheology_i0 = static_cast<Real>(p.rheology_i0),
            .pore_viscosity = static_cast<Real>(p.pore_viscosity),
            .initial_packing = static_cast<Real>(p.solid_fraction),
            .inverse_grain_density = static_cast<Real>(1.0 / p.density)};
}

/// The interaction of a submerged column with its pore water (Wang et al. 2017 Eqs. 13-15) and how the
/// two-fluid solver steps the two phases.
struct PoreCoupling {
    double hydraulic_conductivity = 5e-4; ///< m/s, k
    double min_fluid_fraction = 0.2;      ///< -, floor of phi_l where the solid-fraction sum overshoots
    VolumeFraction volume_fraction = VolumeFraction::kinematic;
    DragPorosity drag_porosity = DragPorosity::grains;
    double fraction_relaxation_time = 0; ///< s, tau_phi of the low-pass filter of phi_l
    double water_level = 0;              ///< m, the free surface at rest (excess pore pressure reference)
    int soil_substeps = 0;               ///< most soil sub-steps per water step (0 = automatic, 1 = lockstep)
};

/// Everything the solvers of one case are given (solver_inputs(), io/case.hpp).
struct SolverInputs {
    TankParameters tank;
    WaterParameters water;
    SoilParameters soil;
    PoreCoupling pore;
};

} // namespace granval::sph
