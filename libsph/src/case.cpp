#include "granval/sph/io/case.hpp"

#include "granval/core/error.hpp"
#include "granval/sph/base/time_step.hpp"
#include "granval/sph/models/flow_angles.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace granval::sph {

double automatic_sound_speed(double gravity, double water_height) {
    return 10.0 * std::sqrt(2.0 * std::max(gravity, 1e-12) * std::max(water_height, 1e-12));
}

// The pore water's c0 (docs/models.md, "Sound speed"): the pore pressure diffuses through the column of
// height H0 in t_d = phi_l g H0^2 / (k c0^2) (the weakly compressible water is far softer than the skeleton);
// the grains settle through the water, drag against buoyant weight (Eqs. 13-14), at w = k (rho~_s/rho~_l - 1)
// phi_s / phi_l^2, i.e. over H0 in t_w = H0 / w. Both scale with 1/k, so their ratio t_d / t_w = g' H0 / c0^2
// with g' = g (rho~_s/rho~_l - 1) phi_s / phi_l is the same for water and glycerine: a pore Mach number
// sqrt(g' H0) / c0 of 0.01 keeps the pressure diffusion 1e4 times faster than the settling.
double pore_sound_speed(double gravity, double density_ratio, double solid_fraction, double column_height) {
    const double reduced_gravity = std::max(gravity, 1e-12) * std::max(density_ratio - 1.0, 1e-12) *
                                   solid_fraction / (1.0 - solid_fraction);
    return 100.0 * std::sqrt(reduced_gravity * column_height);
}

namespace {

/// The value of an option key as its type; the schema has already refused any name not among `names`.
template <class E>
E option(const config::Config& c, const std::string& key, std::initializer_list<std::pair<const char*, E>> names) {
    const std::string v = c.string(key);
    for (const auto& [n, e] : names)
        if (v == n) return e;
    throw Error(key + " = \"" + v + "\" has no meaning in this version of granval");
}

WallCondition wall_condition_of(const config::Config& c, const std::string& key) {
    return option<WallCondition>(c, key, {{"no_slip", WallCondition::NoSlip}, {"free_slip", WallCondition::FreeSlip}});
}

} // namespace

const char* name(KernelKind k) { return k == KernelKind::cubic_spline ? "cubic_spline" : "wendland_c2"; }
const char* name(Precision p) { return p == Precision::float32 ? "float" : "double"; }

CaseSpec resolve_case(const config::Config& c) {
    const std::string& src = c.source();
    auto fail = [&](const std::string& msg) { throw Error(src + ": " + msg); };
    CaseSpec s{};
    s.name = c.string("case.name");
    s.tank_length = c.real("tank.length");
    s.tank_height = c.real("tank.height");
    s.tank_width = c.real("tank.width");
    const double cl = c.real("water.column_length"), ch = c.real("water.column_height"), level = c.real("water.level");
    if ((cl > 0) != (ch > 0))
        fail("water.column_length = " + config::format_real(cl) + " and water.column_height = " + config::format_real(ch) +
             " m: give both (a column) or neither");
    if (cl > s.tank_length)
        fail("water.column_length = " + config::format_real(cl) + " m does not fit the tank (tank.length = " +
             config::format_real(s.tank_length) + " m)");
    if (ch > s.tank_height || level > s.tank_height)
        fail("water above the walls: water.column_height = " + config::format_real(ch) + " m, water.level = " +
             config::format_real(level) + " m, tank.height = " + config::format_real(s.tank_height) + " m");
    if (level > 0) s.water.push_back({0.0, s.tank_length, 0.0, level});
    if (cl > 0 && ch > level) s.water.push_back({0.0, cl, level, ch});
    SoilSpec& so = s.soil;
    so.column_length = c.real("soil.column_length");
    so.column_height = c.real("soil.column_height");
    so.column_x0 = c.real("soil.column_x0");
    so.present = so.column_length > 0 || so.column_height > 0;
    if (so.present && !(so.column_length > 0 && so.column_height > 0))
        fail("soil.column_length = " + config::format_real(so.column_length) + " and soil.column_height = " +
             config::format_real(so.column_height) + " m: give both (a column) or neither");
    if (so.present && so.column_x0 + so.column_length > s.tank_length)
        fail("soil.column_length = " + config::format_real(so.column_length) + " m from soil.column_x0 = " +
             config::format_real(so.column_x0) + " m does not fit the tank (tank.length = " + config::format_real(s.tank_length) + " m)");
    if (so.present && so.column_height > s.tank_height)
        fail("soil.column_height = " + config::format_real(so.column_height) + " m is above the walls (tank.height = " +
             config::format_real(s.tank_height) + " m)");
    so.density = c.real("soil.density");
    so.solid_fraction = c.real("soil.initial_solid_fraction");
    so.youngs_modulus = c.real("soil.youngs_modulus");
    so.poisson_ratio = c.real("soil.poisson_ratio");
    so.friction_angle = c.real("soil.friction_angle");
    so.dilatancy_angle = c.real("soil.dilatancy_angle");
    if (so.dilatancy_angle > so.friction_angle)
        fail("soil.dilatancy_angle = " + config::format_real(so.dilatancy_angle) + " deg exceeds soil.friction_angle = " +
             config::format_real(so.friction_angle) + " deg");
    so.cohesion = c.real("soil.cohesion");
    so.artificial_viscosity = c.real("soil.artificial_viscosity");
    so.artificial_stress = c.real("soil.artificial_stress");
    so.wall_condition = wall_condition_of(c, "soil.wall_condition");
    so.basal_friction = c.real("soil.basal_friction");
    so.floor_friction = c.boolean("soil.floor_friction");
    so.side_wall_friction = c.real("soil.side_wall_friction");
    if (so.side_wall_friction > 0 && !(s.tank_width > 0))
        fail("soil.side_wall_friction = " + config::format_real(so.side_wall_friction) +
             " deg needs the distance between the side walls: tank.width is " +
             config::format_real(s.tank_width) + " m, expected > 0");
    so.dilatancy_model = option<DilatancyModel>(
        c, "soil.dilatancy_model", {{"fixed", DilatancyModel::fixed}, {"critical_state", DilatancyModel::critical_state}});
    so.plastic_potential = option<PlasticPotential>(c, "soil.plastic_potential",
                                                    {{"eq3", PlasticPotential::eq3}, {"eq8", PlasticPotential::eq8}});
    so.dilatancy_fraction = option<DilatancyFraction>(
        c, "soil.dilatancy_fraction", {{"state", DilatancyFraction::state}, {"packing", DilatancyFraction::packing}});
    so.equilibrium_solid_fraction = c.real("soil.equilibrium_solid_fraction");
    so.k3 = c.real("soil.k3");
    so.rate_dependence = option<RateDependence>(
        c, "soil.rate_dependence",
        {{"none", RateDependence::none}, {"viscous_number", RateDependence::viscous_number}});
    so.rheology_delta_mu = c.real("soil.rheology_delta_mu");
    so.rheology_i0 = c.real("soil.rheology_i0");
    s.gate.present = so.present && c.boolean("gate.present");
    s.gate.x = c.real("gate.x") > 0 ? c.real("gate.x") : so.column_x0 + so.column_length;
    s.gate.removal = option<GateRemoval>(
        c, "gate.removal",
        {{"instant", GateRemoval::instant}, {"lifted", GateRemoval::lifted}, {"kept", GateRemoval::kept}});
    s.gate.lift_speed = c.real("gate.lift_speed");
    s.gate.wall_condition = option<GateWallCondition>(c, "gate.wall_condition",
                                                      {{"walls", GateWallCondition::walls},
                                                       {"free_slip", GateWallCondition::free_slip},
                                                       {"no_slip", GateWallCondition::no_slip}});
    if (so.present && s.gate.present && (s.gate.x < so.column_x0 + so.column_length - 1e-12 || s.gate.x >= s.tank_length))
        fail("gate.x = " + config::format_real(s.gate.x) + " m must lie between the column face (" +
             config::format_real(so.column_x0 + so.column_length) + " m) and the right wall (" +
             config::format_real(s.tank_length) + " m)");
    if (so.present && !s.water.empty()) {
        // A submerged column: the tank holds a water layer over the whole floor, above the column top.
        if (cl > 0)
            fail("water.column_length = " + config::format_real(cl) + " m with a soil column: a submerged case takes "
                 "a water layer over the whole floor (water.level), not a water column");
        if (level < so.column_height)
            fail("water.level = " + config::format_real(level) + " m is below the soil column top (soil.column_height = " +
                 config::format_real(so.column_height) + " m): a submerged column needs water.level >= soil.column_height");
    }
    if (s.water.empty() && !so.present)
        fail("nothing to simulate: set water.column_length and water.column_height, water.level, or soil.column_length "
             "and soil.column_height");
    s.water_surface = so.present && s.water.empty() ? so.column_height : std::max(level, ch);
    s.water_level = level;
    s.gate_x = so.present ? so.column_x0 + so.column_length : (cl > 0 ? cl : 0.0);

    s.density = c.real("fluid.density");
    s.dynamic_viscosity = c.real("fluid.dynamic_viscosity");
    s.gravity = c.real("gravity.g");
    s.sound_speed = c.real("fluid.sound_speed");
    if (s.sound_speed == 0.0) s.sound_speed = automatic_sound_speed(s.gravity, s.water_surface);
    s.eos_gamma = c.real("fluid.eos_gamma");
    if (s.submerged()) {
        PoreFluidSpec& pf = s.pore;
        pf.grain_diameter = c.real("soil.grain_diameter");
        pf.hydraulic_conductivity = c.real("fluid.hydraulic_conductivity");
        pf.fraction_relaxation_time = c.real("fluid.fraction_relaxation_time");
        pf.volume_fraction = option<VolumeFraction>(
            c, "fluid.volume_fraction",
            {{"kinematic", VolumeFraction::kinematic}, {"dilatancy_state", VolumeFraction::dilatancy_state}});
        pf.drag_porosity = option<DragPorosity>(c, "fluid.drag_porosity",
                                                {{"grains", DragPorosity::grains}, {"water", DragPorosity::water}});
        if (pf.hydraulic_conductivity == 0.0) {
            if (!(s.dynamic_viscosity > 0))
                fail("fluid.hydraulic_conductivity = 0 asks for Kozeny-Carman, which needs fluid.dynamic_viscosity > 0 "
                     "(got " + config::format_real(s.dynamic_viscosity) + " Pa s)");
            pf.kozeny_carman = true;
            const double phi = so.solid_fraction, n = 1.0 - phi;
            pf.hydraulic_conductivity = n * n * n / (150.0 * phi * phi) * pf.grain_diameter * pf.grain_diameter *
                                        s.density * s.gravity / s.dynamic_viscosity;
        }
        if (c.real("fluid.sound_speed") == 0.0)
            s.sound_speed = std::max(s.sound_speed, pore_sound_speed(s.gravity, so.density / s.density,
                                                                     so.solid_fraction, so.column_height));
    }

    s.dx = c.real("sph.dx");
    s.smoothing_ratio = c.real("sph.smoothing_ratio");
    s.kernel = option<KernelKind>(
        c, "sph.kernel", {{"wendland_c2", KernelKind::wendland_c2}, {"cubic_spline", KernelKind::cubic_spline}});
    s.density_diffusion = c.real("sph.density_diffusion");
    s.artificial_viscosity = c.real("sph.artificial_viscosity");
    s.cfl = c.real("sph.cfl");
    s.soil_cfl = c.real("sph.soil_cfl");
    if (s.soil_cfl == 0.0) s.soil_cfl = s.cfl;
    s.wall_repulsion = c.real("sph.wall_repulsion");
    s.wall_layers = static_cast<int>(c.integer("sph.wall_layers"));
    s.wall_condition = wall_condition_of(c, "sph.wall_condition");
    s.precision =
        option<Precision>(c, "sph.precision", {{"double", Precision::float64}, {"float", Precision::float32}});
    s.threads = static_cast<int>(c.integer("sph.threads"));
    s.soil_substeps = static_cast<int>(c.integer("sph.soil_substeps"));
    const double support = 2.0 * s.smoothing_ratio * s.dx;
    if (s.wall_layers * s.dx < support - 1e-12 * s.dx)
        fail("sph.wall_layers = " + std::to_string(s.wall_layers) + " layers of " + config::format_real(s.dx) +
             " m do not cover the kernel support 2h = " + config::format_real(support) + " m; use at least " +
             std::to_string(static_cast<int>(std::ceil(support / s.dx - 1e-9))));

    double count = 0.0;
    for (const Block& b : s.water) count += std::floor((b.x1 - b.x0) / s.dx + 1e-9) * std::floor((b.y1 - b.y0) / s.dx + 1e-9);
    if (so.present) count += std::floor(so.column_length / s.dx + 1e-9) * std::floor(so.column_height / s.dx + 1e-9);
    // (a submerged column's pores hold water particles too: they are in the water layer's count)
    const double wall_count = s.wall_layers * (s.tank_length + 2.0 * s.tank_height) / s.dx;
    constexpr double kMaxParticles = 5e7;
    if (count < 1.0)
        fail("sph.dx = " + config::format_real(s.dx) + (so.present ? " m gives no soil particle" : " m gives no water particle") +
             std::string("; dx must be below the smallest column dimension"));
    if (count + wall_count > kMaxParticles)
        fail("sph.dx = " + config::format_real(s.dx) + " m gives about " + std::to_string(static_cast<long long>(count + wall_count)) +
             " particles, above the limit of 5e7; use a larger dx");
    s.estimated_particles = static_cast<std::size_t>(count);
    s.estimated_wall_particles = static_cast<std::size_t>(wall_count);

    s.end_time = c.real("time.end");
    s.relaxation = c.real("time.relaxation");
    s.output_interval = c.real("output.interval");
    s.write_particles = c.boolean("output.particles");
    s.profile_dx = c.real("output.profile_dx") > 0 ? c.real("output.profile_dx") : s.dx;
    if (s.profile_dx < 0.1 * s.dx || s.profile_dx > s.tank_length)
        fail("output.profile_dx = " + config::format_real(s.profile_dx) +
             " m is out of range; accepted: [sph.dx / 10, "
             "tank.length] = [" +
             config::format_real(0.1 * s.dx) + ", " + config::format_real(s.tank_length) +
             "] m (finer bins than a tenth of a particle only add empty ones)");
    s.front_thickness = c.real("output.front_thickness");
    s.checkpoint_interval = c.real("output.checkpoint_interval");
    s.probes = c.list("output.probes");
    for (std::size_t i = 0; i + 1 < s.probes.size(); i += 2)
        if (s.probes[i] < 0 || s.probes[i] > s.tank_length || s.probes[i + 1] < 0 || s.probes[i + 1] > s.tank_height)
            fail("output.probes: point [" + config::format_real(s.probes[i]) + ", " + config::format_real(s.probes[i + 1]) +
                 "] m lies outside the tank [0, " + config::format_real(s.tank_length) + "] x [0, " +
                 config::format_real(s.tank_height) + "] m");
    return s;
}

RunEstimate estimate_run(const CaseSpec& s) {
    RunEstimate e;
    const double h = s.smoothing_ratio * s.dx;
    const double n_soil = s.soil.present ? std::floor(s.soil.column_length / s.dx + 1e-9) *
                                               std::floor(s.soil.column_height / s.dx + 1e-9)
                                         : 0.0;
    const double n_water = static_cast<double>(s.estimated_particles) - n_soil;
    e.particles = static_cast<double>(s.estimated_particles + s.estimated_wall_particles);
    const double inf = std::numeric_limits<double>::infinity();
    // The stability limits at rest (time_step.hpp): the acoustic CFL of the water, with its density
    // diffusion, and the elastic one of the soil with the P-wave speed sqrt((K + 4G/3) / (rho~_s phi_s)).
    e.water_dt = n_water > 0 ? std::min(s.cfl * h / s.sound_speed,
                                        density_diffusion_limit(h, s.sound_speed, s.density_diffusion))
                             : inf;
    if (s.soil.present) {
        const double E = s.soil.youngs_modulus, nu = s.soil.poisson_ratio;
        const double K = E / (3.0 * (1.0 - 2.0 * nu)), G = E / (2.0 * (1.0 + nu));
        e.soil_dt = s.soil_cfl * h / std::sqrt((K + 4.0 / 3.0 * G) / (s.soil.density * s.soil.solid_fraction));
    } else {
        e.soil_dt = inf;
    }
    const double span = s.end_time + s.relaxation;
    e.steps = span / std::min(e.water_dt, e.soil_dt);
    e.particle_steps =
        (n_soil > 0 ? n_soil * span / e.soil_dt : 0.0) + (n_water > 0 ? n_water * span / e.water_dt : 0.0);
    // t = 0, every interval, and the end time when it is not a multiple of the interval
    const double whole = std::floor(s.end_time / s.output_interval + 1e-9);
    e.outputs = whole + 1.0 + (s.end_time > whole * s.output_interval * (1.0 + 1e-9) ? 1.0 : 0.0);
    e.profile_bins = std::ceil(s.tank_length / s.profile_dx);
    // particles.h5: position, velocity and up to a dozen scalar fields per particle, in doubles
    constexpr double kSnapshotBytesPerParticle = 20 * 8;
    constexpr double kStateBytesPerParticle = 2000; // fields, neighbour lists and checkpoint copies
    const double profile_bytes = e.outputs * e.profile_bins * 8.0;
    e.output_bytes =
        (s.write_particles ? e.outputs * e.particles * kSnapshotBytesPerParticle : 0.0) + profile_bytes;
    e.memory_bytes = e.particles * kStateBytesPerParticle + 3.0 * profile_bytes; // series, checkpoint, file
    return e;
}

std::string describe_estimate(const RunEstimate& e) {
    std::ostringstream o;
    o << std::setprecision(2) << e.steps << " steps, " << e.outputs << " outputs, " << e.output_bytes / 1e6
      << " MB of output files, " << e.memory_bytes / 1e9 << " GB of memory";
    return o.str();
}

void check_run_limits(const RunEstimate& e, const CaseSpec& s, const std::string& source) {
    auto num = [](double v) {
        std::ostringstream o;
        o << std::setprecision(2) << v;
        return o.str();
    };
    auto refuse = [&](const std::string& what, double value, double limit, const std::string& keys) {
        throw Error(source + ": the run would take about " + num(value) + " " + what +
                    ", above the limit of " + num(limit) + "; change " + keys +
                    ", or run with --force to start it anyway");
    };
    const std::string stiffness =
        s.soil.present ? "soil.youngs_modulus, soil.poisson_ratio, soil.density" : "fluid.sound_speed";
    if (!(e.particle_steps <= kMaxParticleSteps))
        refuse("particle-steps (" + num(e.steps) + " steps of " + num(std::min(e.water_dt, e.soil_dt)) +
                   " s)",
               e.particle_steps, kMaxParticleSteps,
               "time.end = " + config::format_real(s.end_time) + " s, sph.dx or " + stiffness);
    if (!(e.outputs <= kMaxOutputs))
        refuse("outputs", e.outputs, kMaxOutputs,
               "output.interval = " + config::format_real(s.output_interval) + " s");
    if (!(e.profile_bins <= kMaxProfileBins))
        refuse("profile bins per output", e.profile_bins, kMaxProfileBins,
               "output.profile_dx = " + config::format_real(s.profile_dx) + " m");
    if (!(e.output_bytes <= kMaxOutputBytes))
        refuse("bytes of output files", e.output_bytes, kMaxOutputBytes,
               "output.interval = " + config::format_real(s.output_interval) +
                   " s, output.particles or "
                   "output.profile_dx");
    if (!(e.memory_bytes <= kMaxMemoryBytes))
        refuse("bytes of memory", e.memory_bytes, kMaxMemoryBytes,
               "sph.dx, output.profile_dx or output.interval");
}

} // namespace granval::sph
