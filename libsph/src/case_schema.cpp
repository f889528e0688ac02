// Every key of a case file with its kind, unit, default and range (case_schema(), io/case.hpp); docs/cases.md
// is generated from it (`granval cases --markdown`).
#include "granval/core/validation_keys.hpp"
#include "granval/sph/io/case.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granval::sph {

using config::Kind;

const config::Schema& case_schema() {
    static const config::Schema schema = [] {
        config::Schema s;
        s.add({.key = "case.name", .kind = Kind::String, .doc = "name of the case, used for report folders",
               .default_value = std::string("unnamed")});
        s.add({.key = "case.description", .kind = Kind::String, .doc = "free text: what the case reproduces and its source",
               .default_value = std::string("")});
        s.add({.key = "tank.length",
               .kind = Kind::Real,
               .unit = "m",
               .doc = "inner length of the tank; left wall at x = 0, right wall at x = length",
               .min = 0.0,
               .max = 100.0,
               .min_exclusive = true});
        s.add({.key = "tank.height",
               .kind = Kind::Real,
               .unit = "m",
               .doc = "height of the side walls above the floor (y = 0)",
               .min = 0.0,
               .max = 100.0,
               .min_exclusive = true});
        s.add(
            {.key = "tank.width",
             .kind = Kind::Real,
             .unit = "m",
             .doc =
                 "distance between the tank's side walls, out of the model's plane (the paper's tank: 0.10); "
                 "used only by soil.side_wall_friction; 0 = not given",
             .default_value = 0.0,
             .min = 0.0});
        s.add({.key = "water.column_length", .kind = Kind::Real, .unit = "m",
               .doc = "length of a water column against the left wall (dam break); 0 = none", .default_value = 0.0,
               .min = 0.0});
        s.add({.key = "water.column_height", .kind = Kind::Real, .unit = "m", .doc = "height of that water column",
               .default_value = 0.0, .min = 0.0});
        s.add({.key = "water.level", .kind = Kind::Real, .unit = "m",
               .doc = "depth of a water layer over the whole tank floor; 0 = none", .default_value = 0.0, .min = 0.0});
        s.add({.key = "soil.column_length", .kind = Kind::Real, .unit = "m",
               .doc = "length L0 of a dry granular column standing on the floor; 0 = no soil", .default_value = 0.0,
               .min = 0.0});
        s.add({.key = "soil.column_height", .kind = Kind::Real, .unit = "m", .doc = "height H0 of that column",
               .default_value = 0.0, .min = 0.0});
        s.add({.key = "soil.column_x0", .kind = Kind::Real, .unit = "m",
               .doc = "x of the column's left edge (0: against the left wall)", .default_value = 0.0, .min = 0.0});
        s.add({.key = "soil.density",
               .kind = Kind::Real,
               .unit = "kg/m^3",
               .doc = "grain (intrinsic) density rho~_s; the bulk density is rho~_s phi_s",
               .default_value = 2500.0,
               .min = 100.0,
               .max = 25000.0});
        s.add({.key = "soil.initial_solid_fraction", .kind = Kind::Real, .unit = "-",
               .doc = "solid fraction phi_s of the initial packing", .default_value = 0.6, .min = 0.0, .max = 1.0,
               .min_exclusive = true, .max_exclusive = true});
        s.add({.key = "soil.youngs_modulus",
               .kind = Kind::Real,
               .unit = "Pa",
               .doc = "Young's modulus E (Table I: 150 MPa); "
                      "above 1e12 Pa (stiffer than diamond) the time step would vanish",
               .default_value = 150e6,
               .min = 0.0,
               .max = 1e12,
               .min_exclusive = true});
        s.add({.key = "soil.poisson_ratio",
               .kind = Kind::Real,
               .unit = "-",
               .doc =
                   "Poisson ratio nu, in (0, 0.49]: towards 0.5 the bulk modulus E / (3 (1 - 2 nu)) and with "
                   "it the P-wave speed grow without bound, and the time step vanishes",
               .default_value = 0.3,
               .min = 0.0,
               .max = 0.49,
               .min_exclusive = true});
        s.add({.key = "soil.friction_angle", .kind = Kind::Real, .unit = "deg",
               .doc = "internal friction angle theta, in (0, 90) (Table I: 25)", .default_value = 25.0, .min = 0.0,
               .max = 90.0, .min_exclusive = true, .max_exclusive = true});
        s.add({.key = "soil.dilatancy_angle", .kind = Kind::Real, .unit = "deg",
               .doc = "fixed dilatancy angle psi, in [0, soil.friction_angle]", .default_value = 0.0, .min = 0.0,
               .max = 90.0});
        s.add({.key = "soil.cohesion", .kind = Kind::Real, .unit = "Pa", .doc = "cohesion c (dry sand: 0)",
               .default_value = 0.0, .min = 0.0});
        s.add({.key = "soil.artificial_viscosity", .kind = Kind::Real, .unit = "-",
               .doc = "alpha of Monaghan's artificial viscosity in the soil (with the elastic wave speed)",
               .default_value = 0.1, .min = 0.0, .max = 1.0});
        s.add({.key = "soil.artificial_stress", .kind = Kind::Real, .unit = "-",
               .doc = "epsilon of the Gray-Monaghan (2001) artificial stress against the tensile instability; 0 = off",
               .default_value = 0.3, .min = 0.0, .max = 1.0});
        s.add({.key = "soil.wall_condition",
               .kind = Kind::Choice,
               .doc = "velocity condition of the soil at the tank walls (and at the gate, unless "
                      "gate.wall_condition)",
               .default_value = std::string("no_slip"),
               .choices = {"no_slip", "free_slip"}});
        s.add({.key = "soil.basal_friction", .kind = Kind::Real, .unit = "deg",
               .doc = "Coulomb friction angle of the floor (free-slip floor, shear stress capped at tan(phi_b) |sigma_yy|); "
                      "0 = the floor follows soil.wall_condition", .default_value = 0.0, .min = 0.0, .max = 90.0,
               .max_exclusive = true});
        s.add({.key = "soil.floor_friction", .kind = Kind::Boolean,
               .doc = "the floor resists each soil particle's slip with at least Coulomb friction, tan(phi_b) (or "
                      "tan(theta) on a no-slip floor) times the normal force it exerts on it, also where the "
                      "particle's stress is zero (a thinned toe at the tension cut-off); free-slip floors: none "
                      "(soil_wall_boundary.hpp, docs/models.md)",
               .default_value = true});
        s.add({.key = "soil.side_wall_friction",
               .kind = Kind::Real,
               .unit = "deg",
               .doc = "Coulomb friction angle delta_w of the grains on the two side walls tank.width apart: "
                      "a drag "
                      "2 tan(delta_w) |sigma'_zz| / W per unit volume against the slip, which a plane-strain "
                      "model "
                      "lacks (models/side_wall_friction.hpp); not in the seed paper's model; 0 = none",
               .default_value = 0.0,
               .min = 0.0,
               .max = 90.0,
               .max_exclusive = true});
        s.add({.key = "soil.dilatancy_model", .kind = Kind::Choice,
               .doc = "fixed: soil.dilatancy_angle throughout; critical_state: psi from the solid fraction, tan psi = "
                      "K3 (phi - phi_eq), phi evolving with the shear (Wang et al. 2017 Eqs. 8-11, docs/models.md); "
                      "dry runs with the eq8 potential: loose and dense alike at dx = 5 mm, the dense one 23 % farther at "
                      "dx = 4 mm, E = 150 MPa (docs/validation.md)",
               .default_value = std::string("fixed"), .choices = {"fixed", "critical_state"}});
        s.add({.key = "soil.plastic_potential", .kind = Kind::Choice,
               .doc = "slope beta of the plastic potential H = sqrt(J2) + beta I1: eq3 = 3 sin psi (Eq. 3 as printed; the "
                      "skeleton then dilates 18 sin psi times the shear rate of Eq. 8); eq8 = tan(psi) / 6 (dilates at "
                      "Eq. 8's rate, tan psi times that shear rate; docs/models.md)",
               .default_value = std::string("eq8"), .choices = {"eq8", "eq3"}});
        s.add({.key = "soil.dilatancy_fraction", .kind = Kind::Choice,
               .doc = "the phi of tan psi = K3 (phi - phi_eq) (critical_state): state = phi of Eq. (8), relaxing with the "
                      "plastic shear whether or not the skeleton's volume changes; packing = the skeleton's packing "
                      "rho / rho~_s, which changes only as fast as the pore water can drain (docs/models.md)",
               .default_value = std::string("state"), .choices = {"state", "packing"}});
        s.add({.key = "soil.equilibrium_solid_fraction", .kind = Kind::Real, .unit = "-",
               .doc = "critical-state solid fraction phi_eq (Table I: 0.58)", .default_value = 0.58, .min = 0.0, .max = 1.0,
               .min_exclusive = true, .max_exclusive = true});
        s.add({.key = "soil.k3", .kind = Kind::Real, .unit = "-", .doc = "K3 of tan psi = K3 (phi - phi_eq) (Table I: 4.0)",
               .default_value = 4.0, .min = 0.0});
        s.add({.key = "soil.rate_dependence", .kind = Kind::Choice,
               .doc = "none: the paper's rate-independent skeleton; viscous_number: the friction tan(theta) + "
                      "mu(I_v) - mu_1 and the critical fraction phi_eq / (1 + I_v^(1/2)) depend on the viscous "
                      "number I_v = eta_f gamma_dot / p' of the pore fluid (Boyer et al. 2011; not in the paper's "
                      "model; I_v = 0 in a dry case; docs/models.md)",
               .default_value = std::string("none"), .choices = {"none", "viscous_number"}});
        s.add({.key = "soil.rheology_delta_mu", .kind = Kind::Real, .unit = "-",
               .doc = "mu_2 - mu_1 of mu(I_v) (soil.rate_dependence = viscous_number; Boyer et al. 2011: 0.38)",
               .default_value = 0.38, .min = 0.0, .max = 2.0});
        s.add({.key = "soil.rheology_i0", .kind = Kind::Real, .unit = "-",
               .doc = "I_0 of mu(I_v) (soil.rate_dependence = viscous_number; Boyer et al. 2011: 0.005)",
               .default_value = 0.005, .min = 0.0, .max = 1.0, .min_exclusive = true});
        s.add({.key = "soil.grain_diameter", .kind = Kind::Real, .unit = "m",
               .doc = "grain diameter d, for the Kozeny-Carman conductivity (Eq. 15; Table I: 300 um)",
               .default_value = 300e-6, .min = 0.0, .min_exclusive = true});
        s.add({.key = "gate.present", .kind = Kind::Boolean,
               .doc = "a gate of wall particles holds the soil column's face until t = 0", .default_value = true});
        s.add({.key = "gate.x", .kind = Kind::Real, .unit = "m",
               .doc = "x of the gate's soil-side face; 0 = the column face (column_x0 + column_length)",
               .default_value = 0.0, .min = 0.0});
        s.add({.key = "gate.removal", .kind = Kind::Choice, .doc = "how the gate leaves at t = 0; kept: it stays (a column at rest, e.g. the consolidation check)",
               .default_value = std::string("instant"), .choices = {"instant", "lifted", "kept"}});
        s.add({.key = "gate.lift_speed", .kind = Kind::Real, .unit = "m/s",
               .doc = "upward speed of a lifted gate", .default_value = 1.0, .min = 0.0, .min_exclusive = true});
        s.add({.key = "gate.wall_condition",
               .kind = Kind::Choice,
               .doc = "velocity condition of the soil at the gate; walls: as soil.wall_condition. A lifted "
                      "no-slip gate shears the soil beside it at lift_speed / dx and heaves the column "
                      "(docs/models.md)",
               .default_value = std::string("walls"),
               .choices = {"walls", "free_slip", "no_slip"}});
        s.add({.key = "fluid.density",
               .kind = Kind::Real,
               .unit = "kg/m^3",
               .doc = "reference (intrinsic) density of the liquid",
               .default_value = 1000.0,
               .min = 100.0,
               .max = 25000.0});
        s.add({.key = "fluid.dynamic_viscosity", .kind = Kind::Real, .unit = "Pa s",
               .doc = "dynamic viscosity mu (water 1e-3, glycerine solution of the paper 1.2e-2)", .default_value = 1e-3,
               .min = 0.0});
        s.add({.key = "fluid.sound_speed",
               .kind = Kind::Real,
               .unit = "m/s",
               .doc = "numerical sound speed c0 of the Tait equation; 0 = automatic: 10 sqrt(2 g H_water), "
                      "and for a submerged column at least 100 sqrt(g' H0), g' = g (rho~_s/rho~_l - 1) "
                      "phi_s/phi_l, whatever E: the pore pressure diffuses 1e4 times faster than the grains "
                      "settle (docs/models.md); at most 1e4 m/s",
               .default_value = 0.0,
               .min = 0.0,
               .max = 1e4});
        s.add({.key = "fluid.hydraulic_conductivity", .kind = Kind::Real, .unit = "m/s",
               .doc = "hydraulic conductivity k of the submerged column in the Darcy drag C_d = phi_l^2 rho~_l g / k "
                      "(Eqs. 13-14; Table I: 5e-4 water, 5e-5 glycerine solution); 0 = Kozeny-Carman (Eq. 15) from "
                      "soil.grain_diameter, soil.initial_solid_fraction and fluid.dynamic_viscosity",
               .default_value = 5e-4, .min = 0.0});
        s.add({.key = "fluid.volume_fraction", .kind = Kind::Choice,
               .doc = "what a soil particle lends the mixture's solid fraction: kinematic = its packing rho_s / rho~_s "
                      "(the grains' real volume; dilatancy acts through the flow rule), dilatancy_state = its phi of "
                      "Eq. 8 (the authors' code); docs/models.md", .default_value = std::string("kinematic"),
               .choices = {"kinematic", "dilatancy_state"}});
        s.add({.key = "fluid.drag_porosity", .kind = Kind::Choice,
               .doc = "whose porosity phi_l enters the drag coefficient phi_l^2 rho~_l g / k of a soil-water pair "
                      "(Eq. 14): grains = the soil particle's packing 1 - rho_s / rho~_s, water = the water "
                      "particle's fraction (the authors' code); they differ at the column's surface; docs/models.md",
               .default_value = std::string("grains"), .choices = {"grains", "water"}});
        s.add({.key = "fluid.fraction_relaxation_time", .kind = Kind::Real, .unit = "s",
               .doc = "time constant with which a water particle's volume fraction phi_l follows the soil around it (a "
                      "low-pass filter of the particle noise of the soil; docs/models.md); 0 = none (recommended)", .default_value = 0.0,
               .min = 0.0});
        s.add({.key = "fluid.eos_gamma", .kind = Kind::Real, .unit = "-", .doc = "exponent of the Tait equation of state",
               .default_value = 7.0, .min = 1.0, .max = 10.0});
        s.add({.key = "gravity.g", .kind = Kind::Real, .unit = "m/s^2", .doc = "gravitational acceleration (acts towards -y)",
               .default_value = 9.81, .min = 0.0});
        s.add({.key = "sph.dx", .kind = Kind::Real, .unit = "m", .doc = "initial particle spacing", .min = 0.0,
               .min_exclusive = true});
        s.add({.key = "sph.kernel", .kind = Kind::Choice, .doc = "smoothing kernel",
               .default_value = std::string("wendland_c2"), .choices = {"wendland_c2", "cubic_spline"}});
        s.add({.key = "sph.smoothing_ratio", .kind = Kind::Real, .unit = "-",
               .doc = "smoothing length over particle spacing, h/dx (support radius 2h); below 2 the Wendland C2 square lattice "
                      "rearranges under hydrostatic load (docs/validation.md)", .default_value = 2.0,
               .min = 1.0, .max = 2.5});
        s.add({.key = "sph.density_diffusion",
               .kind = Kind::Real,
               .unit = "-",
               .doc = "delta of the delta-SPH density diffusion (0 = off); water cases above 0.4 step below "
                      "0.1 h / (delta c0), its stability limit in the second-order step (time_step.hpp)",
               .default_value = 0.1,
               .min = 0.0,
               .max = 1.0});
        s.add({.key = "sph.artificial_viscosity", .kind = Kind::Real, .unit = "-",
               .doc = "alpha of Monaghan's artificial viscosity", .default_value = 0.01, .min = 0.0, .max = 1.0});
        s.add({.key = "sph.wall_repulsion", .kind = Kind::Real, .unit = "-",
               .doc = "strength D / (g H) of the walls' Lennard-Jones repulsion on the pore water of a submerged column, "
                      "within 0.8 dx of a wall particle (Monaghan 1994: D = 5 g H, H the water depth; 0 = off; "
                      "single-phase water does not use it)",
               .default_value = 5.0, .min = 0.0, .max = 100.0});
        s.add({.key = "sph.cfl", .kind = Kind::Real, .unit = "-", .doc = "Courant number of the acoustic time-step limit",
               .default_value = 0.25, .min = 0.0, .max = 1.0, .min_exclusive = true});
        s.add({.key = "sph.soil_cfl", .kind = Kind::Real, .unit = "-",
               .doc = "Courant number of the soil's elastic time-step limit, on its P-wave speed (0 = sph.cfl)",
               .default_value = 0.0, .min = 0.0, .max = 1.0});
        s.add({.key = "sph.soil_substeps",
               .kind = Kind::Integer,
               .doc = "submerged cases: most soil sub-steps per water step. The skeleton's elastic limit "
                      "(E = 150 MPa: 0.78 us at dx = 1.25 mm) is 3.2x below the pore water's (2.5 us), so "
                      "the water takes its own step and the soil sub-steps inside it, each within the "
                      "soil's limit (3 at Table I's E, dx = 1.25 mm); 0 = as many as that needs (at most "
                      "32), 1 = both phases in lockstep at the smaller limit (docs/models.md)",
               .default_value = std::int64_t{0},
               .min = 0.0,
               .max = 32.0});
        s.add({.key = "sph.wall_layers", .kind = Kind::Integer, .doc = "layers of wall particles (must cover the support 2h)",
               .default_value = std::int64_t{4}, .min = 1.0, .max = 10.0});
        s.add({.key = "sph.wall_condition", .kind = Kind::Choice, .doc = "velocity condition of the fluid at walls",
               .default_value = std::string("no_slip"), .choices = {"no_slip", "free_slip"}});
        s.add({.key = "sph.precision", .kind = Kind::Choice, .doc = "floating-point type of the particle fields",
               .default_value = std::string("double"), .choices = {"double", "float"}});
        s.add({.key = "sph.threads",
               .kind = Kind::Integer,
               .doc = "OpenMP threads; 0 = the cores that other processes leave free, looked at again every 10 s "
                      "(OMP_NUM_THREADS, when set, decides instead)",
               .default_value = std::int64_t{0}, .min = 0.0, .max = 1024.0});
        s.add({.key = "time.end", .kind = Kind::Real, .unit = "s", .doc = "simulated time to reach", .min = 0.0,
               .min_exclusive = true});
        s.add({.key = "time.relaxation", .kind = Kind::Real, .unit = "s",
               .doc = "damped settling before the release at t = 0: velocities relax with time constant relaxation/20 "
                      "and are zeroed at t = 0, so the initial state is in discrete equilibrium (0 = none)",
               .default_value = 0.0, .min = 0.0});
        s.add({.key = "output.interval", .kind = Kind::Real, .unit = "s",
               .doc = "simulated time between outputs (snapshots, profiles, diagnostics, probes)", .default_value = 0.01,
               .min = 0.0, .min_exclusive = true});
        s.add({.key = "output.particles", .kind = Kind::Boolean, .doc = "write particles.h5 + particles.xdmf snapshots",
               .default_value = true});
        s.add({.key = "output.profile_dx",
               .kind = Kind::Real,
               .unit = "m",
               .doc = "spacing of the x grid of profiles.h5, at least sph.dx / 10; 0 = sph.dx",
               .default_value = 0.0,
               .min = 0.0});
        s.add({.key = "output.front_thickness", .kind = Kind::Real, .unit = "m",
               .doc = "granular runs: also write to run.json the runout where the final deposit thins to this "
                      "thickness (runout_at_thickness: the same physical edge at every resolution, docs/formats.md); "
                      "0 = not written",
               .default_value = 0.0, .min = 0.0});
        s.add({.key = "output.probes", .kind = Kind::PointList, .unit = "m",
               .doc = "points [[x, y], ...] where pressure is sampled at every output (probes.csv)",
               .default_value = std::vector<double>{}});
        s.add({.key = "output.checkpoint_interval", .kind = Kind::Real, .unit = "s (wall clock)",
               .doc = "wall-clock time between checkpoints for --resume (one is also written on interruption)",
               .default_value = 600.0, .min = 0.01});
        config::add_validation_keys(s, false); // [validation]: read by compare, ignored here
        return s;
    }();
    return schema;
}

} // namespace granval::sph
