// The solvers' parameter structs from a resolved case (solvers/parameters.hpp): the case file's degrees
// become radians and its friction options coefficients, here and nowhere else.
#include "granval/sph/io/case.hpp"
#include "granval/sph/models/flow_angles.hpp"

#include <cmath>

namespace granval::sph {

double floor_friction_coefficient(const SoilSpec& s) {
    if (!s.floor_friction) return 0.0;
    if (s.basal_friction > 0.0) return std::tan(radians(s.basal_friction));
    return s.wall_condition == WallCondition::FreeSlip ? 0.0 : std::tan(radians(s.friction_angle));
}

SolverInputs solver_inputs(const CaseSpec& c) {
    SolverInputs in;
    in.tank = {.length = c.tank_length,
               .height = c.tank_height,
               .width = c.tank_width,
               .dx = c.dx,
               .smoothing_ratio = c.smoothing_ratio,
               .wall_layers = c.wall_layers,
               .gravity = c.gravity};
    in.water = {.blocks = c.water,
                .surface = c.water_surface,
                .density = c.density,
                .dynamic_viscosity = c.dynamic_viscosity,
                .sound_speed = c.sound_speed,
                .eos_gamma = c.eos_gamma,
                .density_diffusion = c.density_diffusion,
                .artificial_viscosity = c.artificial_viscosity,
                .cfl = c.cfl,
                .wall_repulsion = c.wall_repulsion,
                .wall_condition = c.wall_condition};
    const SoilSpec& s = c.soil;
    in.soil = {.column_length = s.column_length,
               .column_height = s.column_height,
               .column_x0 = s.column_x0,
               .density = s.density,
               .solid_fraction = s.solid_fraction,
               .youngs_modulus = s.youngs_modulus,
               .poisson_ratio = s.poisson_ratio,
               .friction_angle = radians(s.friction_angle),
               .dilatancy_angle = radians(s.dilatancy_angle),
               .cohesion = s.cohesion,
               .plastic_potential = s.plastic_potential,
               .dilatancy_model = s.dilatancy_model,
               .dilatancy_fraction = s.dilatancy_fraction,
               .equilibrium_solid_fraction = s.equilibrium_solid_fraction,
               .k3 = s.k3,
               .rate_dependence = s.rate_dependence,
               .rheology_delta_mu = s.rheology_delta_mu,
               .rheology_i0 = s.rheology_i0,
               .pore_viscosity = c.submerged() ? c.dynamic_viscosity : 0.0,
               .buoyant_fraction = c.submerged() ? 1.0 - c.density / s.density : 1.0,
               .artificial_viscosity = s.artificial_viscosity,
               .artificial_stress = s.artificial_stress,
               .wall_condition = s.wall_condition,
               .basal_friction_coefficient = std::tan(radians(s.basal_friction)),
               .floor_friction_coefficient = floor_friction_coefficient(s),
               .side_wall_friction = radians(s.side_wall_friction),
               .cfl = c.soil_cfl,
               .gate = c.gate};
    const PoreFluidSpec& p = c.pore;
    in.pore = {.hydraulic_conductivity = p.hydraulic_conductivity,
               .min_fluid_fraction = p.min_fluid_fraction,
               .volume_fraction = p.volume_fraction,
               .drag_porosity = p.drag_porosity,
               .fraction_relaxation_time = p.fraction_relaxation_time,
               .water_level = c.water_level,
               .soil_substeps = c.soil_substeps};
    return in;
}

} // namespace granval::sph
