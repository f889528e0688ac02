#pragma once
// The case file of `granval simulate`: every key with its unit, default and range (case_schema()), and the
// typed, cross-checked specification the solver runs from (CaseSpec). docs/cases.md is generated from the
// schema (`granval cases --markdown`) and a test keeps the two equal.
#include "granval/core/schema.hpp"
#include "granval/sph/solvers/parameters.hpp"

#include <string>
#include <vector>

namespace granval::sph {

/// Every key a case file accepts.
const config::Schema& case_schema();

/// The case-file names of the options ("double", "cubic_spline"), as run.json and messages print them.
[[nodiscard]] const char* name(KernelKind k);
[[nodiscard]] const char* name(Precision p);

/// A dry granular column (Drucker-Prager soil, docs/models.md); angles in degrees as in the case file.
struct SoilSpec {
    bool present = false;
    double column_length = 0, column_height = 0, column_x0 = 0;    ///< m
    double density = 2500, solid_fraction = 0.6;                   ///< kg/m^3 (grains), -
    double youngs_modulus = 150e6, poisson_ratio = 0.3;            ///< Pa, -
    double friction_angle = 25, dilatancy_angle = 0, cohesion = 0; ///< deg, deg, Pa
    double artificial_viscosity = 0.1, artificial_stress = 0.3;    ///< -, -
    WallCondition wall_condition = WallCondition::NoSlip;
    double basal_friction = 0;     ///< deg, 0 = none
    bool floor_friction = true;    ///< Coulomb friction of the floor on every soil particle near it
    double side_wall_friction = 0; ///< deg, delta_w of the tank's side walls (tank.width); 0 = none
    DilatancyModel dilatancy_model = DilatancyModel::fixed;
    PlasticPotential plastic_potential =
        PlasticPotential::eq8; ///< Eq. 3 as printed, or dilating at Eq. 8's rate
    DilatancyFraction dilatancy_fraction = DilatancyFraction::state;
    double equilibrium_solid_fraction = 0.58, k3 = 4.0;
    RateDependence rate_dependence = RateDependence::none;
    double rheology_delta_mu = 0.38, rheology_i0 = 0.005; ///< mu_2 - mu_1 and I_0 of Boyer et al. 2011
};

/// The interaction of a submerged column with its pore water (Wang et al. 2017 Eqs. 13-15).
struct PoreFluidSpec {
    double hydraulic_conductivity =
        5e-4;                        ///< m/s, k; 0 in the case file = from Kozeny-Carman (then resolved here)
    bool kozeny_carman = false;      ///< k was computed from Eq. (15)
    double grain_diameter = 300e-6;  ///< m, d of Eq. (15)
    double min_fluid_fraction = 0.2; ///< floor of phi_l where the solid-fraction sum overshoots
    VolumeFraction volume_fraction = VolumeFraction::kinematic;
    DragPorosity drag_porosity = DragPorosity::grains;
    double fraction_relaxation_time =
        0.0; ///< s, tau_phi of the low-pass filter of phi_l (two_fluid_solver.hpp)
};

/// The case, resolved and checked for consistency (geometry fits, resolution sane).
struct CaseSpec {
    std::string name;
    // tank: left wall at x = 0, floor at y = 0
    double tank_length, tank_height;
    double tank_width = 0;    ///< m, between the side walls out of the plane; 0 = not given (plane strain)
    std::vector<Block> water; ///< regions initially filled with water
    double water_surface;     ///< m, highest initial water level (hydrostatic initialisation reference)
    // fluid
    double density, dynamic_viscosity, sound_speed, eos_gamma;
    double gravity;
    // numerics
    double dx, smoothing_ratio, density_diffusion, artificial_viscosity, cfl;
    double soil_cfl = 0.25; ///< the soil's Courant number (sph.soil_cfl; = cfl unless given)
    double wall_repulsion;  ///< D / (g H) of the pore water's wall force (models/wall_repulsion.hpp)
    KernelKind kernel = KernelKind::wendland_c2;
    WallCondition wall_condition = WallCondition::NoSlip; ///< the fluid's velocity condition at walls
    Precision precision = Precision::float64;
    int wall_layers, threads;
    int soil_substeps = 0; ///< submerged: most soil sub-steps per water step (0 = automatic, 1 = lockstep)
    // time and output
    double end_time, relaxation, output_interval, profile_dx, checkpoint_interval;
    double front_thickness = 0; ///< m, run.json's runout_at_thickness; 0 = none
    bool write_particles;
    std::vector<double> probes; ///< m, x0, y0, x1, y1, ...
    double gate_x;              ///< m, column face for runout (the water or soil column's right edge)
    SoilSpec soil;              ///< present: a dry granular case (then no water)
    GateSpec gate;
    std::size_t estimated_particles;      ///< soil and water
    std::size_t estimated_wall_particles; ///< walls (and the gate)
    /// Two-fluid case: a soil column in water (soil and water both set).
    [[nodiscard]] bool submerged() const { return soil.present && !water.empty(); }
    PoreFluidSpec pore; ///< the soil-water interaction of a submerged case
    double water_level =
        0; ///< m, the initial free surface of a submerged case (excess pore pressure reference)
};

/// Builds the specification from a loaded configuration; throws granval::Error naming the key and value
/// for contradictions (a column that does not fit the tank, a dx that yields no or too many particles).
CaseSpec resolve_case(const config::Config& cfg);

/// The parameter structs of the solvers (solvers/parameters.hpp) from a resolved case: SI units, angles in
/// radians. Called where a solver is made, so that a spec edited after resolve_case (tests) is what it gets.
[[nodiscard]] SolverInputs solver_inputs(const CaseSpec& spec);

/// mu of the Coulomb floor friction of a soil case: tan(basal_friction) where given, else tan(friction_angle)
/// on a no-slip floor; 0 (none) on a free-slip floor without basal friction or with floor_friction off.
[[nodiscard]] double floor_friction_coefficient(const SoilSpec& s);

/// What a run will take, estimated from the case before it starts: the stability limits at rest, the
/// outputs to time.end, the size of the files and of the state in memory.
struct RunEstimate {
    double particles = 0;      ///< soil, water and wall
    double water_dt = 0;       ///< s, the water's first step (inf: no water)
    double soil_dt = 0;        ///< s, the soil's first step (inf: no soil)
    double steps = 0;          ///< steps of the stiffer phase through relaxation and time.end
    double particle_steps = 0; ///< steps times the particles that take them
    double outputs = 0;        ///< outputs to time.end, the final state included
    double profile_bins = 0;   ///< x positions of one profile
    double output_bytes = 0;   ///< particles.h5 and profiles.h5
    double memory_bytes = 0;   ///< particle state and the profiles held in memory
};
RunEstimate estimate_run(const CaseSpec& spec);
/// "1.2e+04 steps, 1e+02 outputs, ..." for the line simulate prints when it starts.
std::string describe_estimate(const RunEstimate& estimate);

/// The limits a run must stay within unless forced (simulate --force; docs/cases.md "Limits").
inline constexpr double kMaxParticleSteps = 1e12; ///< about a day at 1e7 particle-steps/s
inline constexpr double kMaxOutputs = 1e5;
inline constexpr double kMaxProfileBins = 1e6;
inline constexpr double kMaxOutputBytes = 100e9;
inline constexpr double kMaxMemoryBytes = 16e9;

/// Throws granval::Error naming `source`, the estimate, the limit and the keys that set it when the run
/// would exceed a limit.
void check_run_limits(const RunEstimate& estimate, const CaseSpec& spec, const std::string& source);

/// Automatic numerical sound speed: 10 x the free-fall speed sqrt(2 g H) of the highest water column,
/// which keeps density fluctuations near 1 % (Monaghan 1994).
double automatic_sound_speed(double gravity, double water_height);

/// Automatic sound speed of the pore water of a submerged column (m/s): 100 sqrt(g' H0), g' = g (rho~_s /
/// rho~_l - 1) phi_s / phi_l the column's reduced gravity, H0 its height: the pore pressure then diffuses
/// through the column 1e4 times faster than the grains settle through the water, for any k (docs/models.md).
/// It does not depend on the skeleton's stiffness E.
double pore_sound_speed(double gravity, double density_ratio, double solid_fraction, double column_height);

} // namespace granval::sph
