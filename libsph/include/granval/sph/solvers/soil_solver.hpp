#pragma once
// The dry-soil SPH solver (Bui, Fukagawa, Sako & Ohno 2008, Int. J. Numer. Anal. Meth. Geomech. 32, 1537),
// one time step read as the algorithm:
//   time step -> half kick -> drift positions (and a lifted gate) -> neighbours (one cell list, reorders
//   the soil and its stress) -> wall stress and ghost velocity -> velocity gradient and continuity ->
//   stress update (DruckerPrager::update: Jaumann rotation, elastic predictor, return mapping, tension
//   cut-off) and density drift -> wall stress -> acceleration -> half kick.
// The pair operators (velocity gradient, continuity, momentum with artificial viscosity and stress) are in
// soil_operators.hpp; this class prepares their per-particle fields and assembles their sources.
// Walls (soil_wall_boundary.hpp) carry the extrapolated soil stress, the fixed mass rho_s,bulk dx^2 and a
// ghost velocity (no-slip, free-slip, or a frictional floor); the floor's share of a particle's wall force
// is completed to Coulomb friction where it resists a slip less (coulomb_floor_friction).
#include "granval/core/error.hpp"
#include "granval/sph/base/integrator.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/time_step.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/io/setup.hpp"
#include "granval/sph/models/artificial_stress.hpp"
#include "granval/sph/models/dilatancy.hpp"
#include "granval/sph/models/drucker_prager.hpp"
#include "granval/sph/models/side_wall_friction.hpp"
#include "granval/sph/models/viscous_rheology.hpp"
#include "granval/sph/operators/soil_operators.hpp"
#include "granval/sph/operators/soil_wall_boundary.hpp"
#include "granval/sph/solvers/soil_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace granval::sph {

/// Lowest soil density, as a fraction of the initial bulk density rho_s phi_0. The continuity equation thins
/// out particles that leave the pile at a free surface (a top corner leaving the wall fell to 8 % of rho_0 by
/// 0.26 s); their volume m/rho then outweighs their neighbours' in the velocity gradient and the stress blew
/// up for any h >= 1.6 dx (docs/validation.md, dry resolution study). Grains in contact cannot be that loose:
/// a particle below the floor is a dilute surface layer that the continuum does not describe, and it keeps
/// the floor's volume.
inline constexpr double kSoilDensityFloor = 0.5;

template <int Dim, class Real, class Kernel>
class SoilSolver {
public:
    static_assert(Dim == 2, "the soil solver is plane strain");
    using Set = ParticleSet<Dim, Real>;
    using Tensor = SymTensor<2, Real>;
    using Integrator = KickDriftKick<Dim, Real>;

    explicit SoilSolver(const CaseSpec& c)
        : case_(c), kernel_{static_cast<Real>(c.smoothing_ratio * c.dx)},
          model_(DruckerPrager<Real>::from(
              {static_cast<Real>(c.soil.youngs_modulus), static_cast<Real>(c.soil.poisson_ratio),
               static_cast<Real>(c.soil.friction_angle), static_cast<Real>(c.soil.dilatancy_angle),
               static_cast<Real>(c.soil.cohesion), c.soil.plastic_potential})),
          gravity_{{Real(0), static_cast<Real>(-c.gravity)}},
          bulk_density_(static_cast<Real>(c.soil.density * c.soil.solid_fraction)),
          buoyant_fraction_(static_cast<Real>(c.submerged() ? 1.0 - c.density / c.soil.density : 1.0)),
          free_slip_(c.soil.wall_condition == WallCondition::FreeSlip),
          gate_free_slip_(c.gate.wall_condition == GateWallCondition::walls
                              ? free_slip_
                              : c.gate.wall_condition == GateWallCondition::free_slip),
          basal_tan_(static_cast<Real>(std::tan(radians(c.soil.basal_friction)))),
          floor_tan_(static_cast<Real>(floor_friction_coefficient(c.soil))),
          side_walls_(SideWallFriction<Real>::from(c.soil.side_wall_friction, c.tank_width)),
          critical_state_(c.soil.dilatancy_model == DilatancyModel::critical_state),
          rate_dependent_(c.soil.rate_dependence == RateDependence::viscous_number),
          rheology_(ViscousRheology<Real>::from(static_cast<Real>(c.soil.rheology_delta_mu),
                                                static_cast<Real>(c.soil.rheology_i0),
                                                static_cast<Real>(c.submerged() ? c.dynamic_viscosity : 0.0))),
          packing_dilatancy_(c.soil.dilatancy_fraction == DilatancyFraction::packing),
          initial_packing_(static_cast<Real>(c.soil.solid_fraction)),
          inv_grain_density_(static_cast<Real>(1.0 / c.soil.density)),
          dilatancy_(CriticalStateDilatancy<Real>::from(static_cast<Real>(c.soil.equilibrium_solid_fraction),
                                                        static_cast<Real>(c.soil.k3))) {
        criteria_.cfl = static_cast<Real>(c.soil_cfl);
        wave_speed_ = model_.elastic_wave_speed(bulk_density_);
        w_dx_ = kernel_.W(static_cast<Real>(c.dx));
        grid_ = tank_grid<Dim, Real>(c, kernel_.support());
    }
    SoilSolver(const SoilSolver&) = delete;
    SoilSolver& operator=(const SoilSolver&) = delete;

    /// Lays out the column (square lattice), its geostatic stress regularised onto the cone (the K0 state
    /// lies outside it for theta = 25 deg, docs/models.md), the tank walls and, if the case has one, the
    /// gate.
    void initialise() {
        soil_ = Set{};
        soil_.name = "soil";
        wall_ = Set{};
        wall_.name = "wall";
        state_ = {};
        const SoilSpec& s = case_.soil;
        const double dx = case_.dx;
        // Effective (skeleton) stress from the weight, buoyant when submerged (docs/models.md sec. 2, "Geostatic initial stress").
        const double unit_weight =
            s.density * s.solid_fraction * case_.gravity * static_cast<double>(buoyant_fraction_);
        const auto nx = static_cast<std::int64_t>(std::floor(s.column_length / dx + 1e-9));
        const auto ny = static_cast<std::int64_t>(std::floor(s.column_height / dx + 1e-9));
        std::int64_t id = 0;
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i) {
                const double x = s.column_x0 + (static_cast<double>(i) + 0.5) * dx;
                const double y = (static_cast<double>(j) + 0.5) * dx;
                soil_.add(Vec<Dim, Real>{{static_cast<Real>(x), static_cast<Real>(y)}}, bulk_density_,
                          static_cast<Real>(static_cast<double>(bulk_density_) * dx * dx), id++);
                const Tensor geo = model_.geostatic_stress(static_cast<Real>(s.column_height - y),
                                                           static_cast<Real>(unit_weight));
                state_.append(model_.regularise(geo, model_.friction_angle).stress, Real(0),
                              static_cast<Real>(s.solid_fraction));
            }
        // Tank walls: lattice points outside [0, L] x [0, H_wall] within wall_layers spacings.
        const int layers = case_.wall_layers;
        const auto tx = static_cast<std::int64_t>(std::llround(case_.tank_length / dx));
        const auto ty = static_cast<std::int64_t>(std::llround(case_.tank_height / dx));
        const Real wall_mass = static_cast<Real>(static_cast<double>(bulk_density_) * dx * dx);
        for (std::int64_t j = -layers; j < ty; ++j)
            for (std::int64_t i = -layers; i < tx + layers; ++i) {
                if (i >= 0 && i < tx && j >= 0) continue;
                const double x = (static_cast<double>(i) + 0.5) * case_.tank_length / static_cast<double>(tx);
                const double y = (static_cast<double>(j) + 0.5) * dx;
                wall_.add(Vec<Dim, Real>{{static_cast<Real>(x), static_cast<Real>(y)}}, bulk_density_,
                          wall_mass, id++);
            }
        gate_id0_ = id;
        if (case_.gate.present) {
            const auto gy = static_cast<std::int64_t>(std::ceil((s.column_height + kernel_.support()) / dx));
            for (std::int64_t j = 0; j < gy; ++j)
                for (int k = 0; k < layers; ++k) {
                    const double x = case_.gate.x + (static_cast<double>(k) + 0.5) * dx;
                    const double y = (static_cast<double>(j) + 0.5) * dx;
                    wall_.add(Vec<Dim, Real>{{static_cast<Real>(x), static_cast<Real>(y)}}, bulk_density_,
                              wall_mass, id++);
                }
            gate_in_place_ = true;
        }
        build_soil_cells();
        wall_cells_.build(grid_, wall_);
        update_forces();
    }

    /// Removes the gate (removal = "instant") or sets it moving up at gate.lift_speed ("lifted"); called at t
    /// = 0. removal = "kept" leaves it in place.
    void release() {
        if (!gate_in_place_ || case_.gate.removal == GateRemoval::kept) return;
        if (case_.gate.removal == GateRemoval::instant) {
            remove_gate();
        } else {
            gate_lifting_ = true;
            for (std::size_t w = 0; w < wall_.size(); ++w)
                if (wall_.id[w] >= gate_id0_) wall_.v[1][w] = static_cast<Real>(case_.gate.lift_speed);
        }
        update_forces();
    }

    /// Advances by one step of at most max_dt; returns the step taken.
    Real step(Real max_dt) {
        const Real dt = std::min(stable_dt(), max_dt);
        begin_step(dt);
        update_state(dt);
        end_step(dt);
        return dt;
    }

    // The three phases of step(), public so that the two-fluid solver (two_fluid_solver.hpp) can interleave
    // the pore water between them: the water must see the soil's new positions and solid fractions, and the
    // soil's last acceleration must include the buoyancy computed from the new water pressure.
    /// Half kick, drift (and a lifted gate), cell list of the soil (reorders the soil and its state).
    void begin_step(Real dt) {
        step_dt_ = dt;
        Integrator::kick(soil_, Real(0.5) * dt);
        Integrator::drift_positions(soil_, dt);
        if (gate_lifting_) move_gate(dt);
        build_soil_cells();
    }
    /// Wall state, velocity gradient, stress update (and solid fraction), density drift.
    void update_state(Real dt) {
        extrapolate_wall_state();
        velocity_gradient_and_density_rate();
        update_stress(dt);
        Integrator::drift_density(soil_, dt);
        hold_density_floor();
    }
    /// Accelerations at the new state (with external_acceleration()), half kick, clock.
    void end_step(Real dt) {
        update_forces();
        Integrator::kick(soil_, Real(0.5) * dt);
        time_ += static_cast<double>(dt);
        ++steps_;
        last_dt_ = dt;
    }
    /// Acceleration added to every soil particle's (m/s^2, indexed like soil(); it follows the reordering):
    /// the interaction force of the pore fluid per unit soil mass. Empty = none.
    [[nodiscard]] std::array<std::vector<Real>, Dim>& external_acceleration() { return external_a_; }

    /// Damped settling behind the gate from t = -duration to t = 0 (velocities damped with tau = duration/20,
    /// zeroed at t = 0), as WaterSolver::relax.
    void relax(double duration) {
        if (!(duration > 0.0)) return;
        damped_relaxation(duration, time_, {&soil_}, [this](Real max_dt) { return step(max_dt); });
        reset_history();
    }

    /// Plastic strain back to 0 and the solid fraction to the initial packing: what the settling before the
    /// release did to them is not part of the collapse.
    void reset_history() {
        std::fill(state_.plastic_strain.begin(), state_.plastic_strain.end(), Real(0));
        std::fill(state_.solid_fraction.begin(), state_.solid_fraction.end(),
                  static_cast<Real>(case_.soil.solid_fraction));
    }

    /// Elastic CFL (P-wave speed) and force criteria.
    [[nodiscard]] Real stable_dt() const {
        const auto [vmax, amax] = max_speed_and_acceleration(soil_);
        return criteria_.limits(kernel_.h, wave_speed_, vmax, Real(0), amax).min();
    }

    /// First non-finite field of the soil, as text naming the particle; empty when all are finite.
    [[nodiscard]] std::string find_non_finite() const {
        if (std::string bad = find_non_finite_particle(soil_, "soil"); !bad.empty()) return bad;
        for (std::size_t i = 0; i < soil_.size(); ++i) {
            const Tensor& s = state_.stress[i];
            if (!(std::isfinite(s.xx) && std::isfinite(s.yy) && std::isfinite(s.zz) && std::isfinite(s.xy)))
                return "stress of soil particle " + std::to_string(soil_.id[i]) + " near (" +
                       std::to_string(static_cast<double>(soil_.x[0][i])) + ", " +
                       std::to_string(static_cast<double>(soil_.x[1][i])) + ") m";
        }
        return {};
    }

    [[nodiscard]] double time() const { return time_; }
    [[nodiscard]] long steps() const { return steps_; }
    [[nodiscard]] Real last_dt() const { return last_dt_; }
    [[nodiscard]] Set& soil() { return soil_; }
    [[nodiscard]] const Set& soil() const { return soil_; }
    [[nodiscard]] const Set& wall() const { return wall_; }
    [[nodiscard]] const SoilState<Real>& state() const { return state_; }
    /// The phi of Eq. (10) for particle i: the state of Eq. (8), or its packing (soil.dilatancy_fraction).
    [[nodiscard]] Real dilatancy_fraction(std::size_t i) const {
        return packing_dilatancy_
                   ? dilatancy_.bounded_packing(soil_.rho[i] * inv_grain_density_, initial_packing_)
                   : state_.solid_fraction[i];
    }
    [[nodiscard]] SoilState<Real>& state() { return state_; }
    [[nodiscard]] const Kernel& kernel() const { return kernel_; }
    /// The soil's cell list of the current step (valid after begin_step()).
    [[nodiscard]] const CellList<Dim, Real>& cells() const { return soil_cells_; }
    [[nodiscard]] const DruckerPrager<Real>& model() const { return model_; }
    [[nodiscard]] Real wave_speed() const { return wave_speed_; }
    [[nodiscard]] bool gate_in_place() const { return gate_in_place_; }
    /// Adds the soil's complete state to a checkpoint (checkpoint.hpp): soil and wall sets (the gate may
    /// be moving or gone), stress, plastic strain, solid fraction, the external acceleration, gate and clock.
    template <class Checkpoint>
    void save(Checkpoint& ck) const {
        ck.sets.push_back(soil_);
        ck.sets.back().name = "soil";
        ck.sets.push_back(wall_);
        ck.sets.back().name = "soil_wall";
        const std::size_t n = soil_.size();
        SoilState<Real>::for_each_scalar(state_, [&](const char* name, auto component) {
            std::vector<double>& out = ck.fields[name];
            out.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                out[i] = static_cast<double>(component(i));
        });
        for (int d = 0; d < Dim; ++d)
            ck.fields["soil_external_a" + std::to_string(d)] =
                std::vector<double>(external_a_[d].begin(), external_a_[d].end());
        ck.fields["soil_gate"] = {gate_in_place_ ? 1.0 : 0.0, gate_lifting_ ? 1.0 : 0.0,
                                  static_cast<double>(gate_id0_)};
        ck.fields["soil_clock"] = {time_, static_cast<double>(steps_), static_cast<double>(last_dt_)};
    }

    /// Restores what save() wrote; the next step() continues the run exactly (to round-off).
    template <class Checkpoint>
    void restore(const Checkpoint& ck) {
        auto set_named = [&](const std::string& name) -> const Set& {
            for (const Set& set : ck.sets)
                if (set.name == name) return set;
            throw Error("checkpoint: no particle set '" + name + "'");
        };
        auto field = [&](const std::string& name, std::size_t size) -> const std::vector<double>& {
            const auto it = ck.fields.find(name);
            if (it == ck.fields.end() || it->second.size() != size)
                throw Error("checkpoint: field '" + name + "' missing or of the wrong length");
            return it->second;
        };
        soil_ = set_named("soil");
        soil_.name = "soil";
        wall_ = set_named("soil_wall");
        wall_.name = "wall";
        const std::size_t n = soil_.size();
        state_ = {};
        state_.resize(n);
        SoilState<Real>::for_each_scalar(state_, [&](const char* name, auto component) {
            const std::vector<double>& in = field(name, n);
            for (std::size_t i = 0; i < n; ++i)
                component(i) = static_cast<Real>(in[i]);
        });
        for (int d = 0; d < Dim; ++d) {
            const auto it = ck.fields.find("soil_external_a" + std::to_string(d));
            external_a_[d].clear();
            if (it != ck.fields.end() && it->second.size() == n)
                for (double a : it->second)
                    external_a_[d].push_back(static_cast<Real>(a));
        }
        const auto& gate = field("soil_gate", 3);
        gate_in_place_ = gate[0] != 0.0;
        gate_lifting_ = gate[1] != 0.0;
        gate_id0_ = static_cast<std::int64_t>(gate[2]); // tells the floor and side walls from the gate
        const auto& clock = field("soil_clock", 3);
        time_ = clock[0];
        steps_ = static_cast<long>(clock[1]);
        last_dt_ = static_cast<Real>(clock[2]);
        step_dt_ = last_dt_;
        build_soil_cells();
        wall_cells_.build(grid_, wall_);
    }

    /// Recomputes walls and accelerations after the state was edited (tests).
    void refresh() {
        build_soil_cells();
        update_forces();
    }

private:
    void remove_gate() {
        Set kept;
        kept.name = wall_.name;
        for (std::size_t w = 0; w < wall_.size(); ++w)
            if (wall_.id[w] < gate_id0_) kept.add(wall_.position(w), wall_.rho[w], wall_.m[w], wall_.id[w]);
        wall_ = std::move(kept);
        wall_cells_.build(grid_, wall_);
        gate_in_place_ = gate_lifting_ = false;
    }

    void move_gate(Real dt) {
        Real lowest = std::numeric_limits<Real>::max();
        for (std::size_t w = 0; w < wall_.size(); ++w)
            if (wall_.id[w] >= gate_id0_) {
                wall_.x[1][w] += dt * wall_.v[1][w];
                lowest = std::min(lowest, wall_.x[1][w]);
            }
        // Gone once its lowest particle is a support above the initial column top.
        if (lowest > static_cast<Real>(case_.soil.column_height) + kernel_.support())
            remove_gate();
        else
            wall_cells_.build(grid_, wall_);
    }

    /// Cell list of the soil; the stress and plastic strain follow the reordering through the ids.
    void build_soil_cells() {
        const std::vector<std::int64_t> before = soil_.id;
        soil_cells_.build(grid_, soil_);
        if (before == soil_.id) return;
        const std::vector<std::size_t> from = old_index_by_id(before, soil_.id);
        state_.for_each_array([&from](auto& a) { a = gathered(a, from); });
        if (!external_a_[0].empty())
            for (int d = 0; d < Dim; ++d)
                external_a_[d] = gathered(external_a_[d], from);
    }

    void extrapolate_wall_state() {
        extrapolate_soil_wall_state<Dim, Real>(
            kernel_, wall_, soil_, soil_cells_, state_.stress, gravity_, external_a_,
            SoilWallCondition<Real>{free_slip_, basal_tan_, gate_id0_, gate_free_slip_}, wall_stress_,
            ghost_v_);
    }

    void hold_density_floor() {
        const Real floor = static_cast<Real>(kSoilDensityFloor) * bulk_density_;
        for (Real& rho : soil_.rho)
            rho = std::max(rho, floor);
    }

    void velocity_gradient_and_density_rate() {
        const std::size_t n = soil_.size(), nw = wall_.size();
        L_.resize(n);
        soil_volume_.resize(n);
        wall_volume_.resize(nw);
        for (std::size_t i = 0; i < n; ++i)
            soil_volume_[i] = soil_.m[i] / soil_.rho[i];
        for (std::size_t w = 0; w < nw; ++w)
            wall_volume_[w] = wall_.m[w] / wall_.rho[w];
        const SoilKinematicSource<Real> soil{soil_.x[0].data(), soil_.x[1].data(), soil_.v[0].data(),
                                             soil_.v[1].data(), soil_.m.data(),    soil_volume_.data()};
        const SoilKinematicSource<Real> wall{wall_.x[0].data(),  wall_.x[1].data(), ghost_v_[0].data(),
                                             ghost_v_[1].data(), wall_.m.data(),    wall_volume_.data()};
        soil_velocity_gradient_and_density_rate(kernel_, soil, n, soil_cells_, wall, nw, wall_cells_,
                                                L_.data(), soil_.drho.data());
    }

    void update_stress(Real dt) {
        const std::size_t n = soil_.size();
#pragma omp parallel for schedule(static) if (n > kWallParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            // Critical state: this particle's psi from its phi (Eq. 10), theta + psi in the yield function
            // (Eq. 11), then phi relaxes towards phi_eq with the shear of the step (Eq. 8). With the rate
            // option, theta and phi_eq are those at this particle's viscous number (viscous_rheology.hpp).
            CriticalStateDilatancy<Real> dilatancy = dilatancy_;
            Real theta = model_.friction_angle;
            if (rate_dependent_) {
                const Real iv = rheology_.viscous_number(strain_rate(L_[i]), state_.stress[i]);
                theta = rheology_.friction_angle(theta, iv, dilatancy_.phi_eq);
                dilatancy.phi_eq = ViscousRheology<Real>::critical_fraction(dilatancy_.phi_eq, iv);
            }
            const FlowAngles<Real> angles = critical_state_ ? dilatancy.angles(dilatancy_fraction(i), theta)
                                                            : FlowAngles<Real>{theta, model_.dilatancy_angle};
            const StressUpdate<Real> u = model_.update(state_.stress[i], L_[i], dt, angles);
            state_.stress[i] = u.stress;
            state_.plastic_strain[i] += u.plastic_shear_strain;
            if (critical_state_)
                state_.solid_fraction[i] =
                    dilatancy.evolve(state_.solid_fraction[i], u.plastic_shear_strain / dt, dt);
        }
    }

    void update_forces() {
        extrapolate_wall_state();
        accelerate();
    }

    void accelerate() {
        const std::size_t n = soil_.size(), nw = wall_.size();
        const Real eps = static_cast<Real>(case_.soil.artificial_stress);
        // Struct-of-arrays of sigma / rho^2 and of the artificial stress R for the pair loop (walls: R = 0),
        // so that it runs branch-free over each candidate range and vectorises.
        auto resize = [](std::array<std::vector<Real>, 6>& a, std::size_t size) {
            for (auto& c : a)
                c.assign(size, Real(0));
        };
        resize(soil_sr_, n);
        resize(wall_sr_, nw);
#pragma omp parallel for schedule(static) if (n > kWallParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            const Real inv2 = Real(1) / (soil_.rho[i] * soil_.rho[i]);
            const Tensor& sig = state_.stress[i];
            soil_sr_[0][i] = inv2 * sig.xx;
            soil_sr_[1][i] = inv2 * sig.yy;
            soil_sr_[2][i] = inv2 * sig.xy;
            if (eps > 0) {
                const Tensor R = artificial_stress(sig, soil_.rho[i], eps);
                soil_sr_[3][i] = R.xx;
                soil_sr_[4][i] = R.yy;
                soil_sr_[5][i] = R.xy;
            }
            soil_.p[i] = mean_pressure(sig);
        }
        wall_floor_.resize(nw);
        for (std::size_t w = 0; w < nw; ++w) {
            wall_floor_[w] = is_soil_floor(wall_, w, gate_id0_) ? Real(1) : Real(0);
            const Real inv2 = Real(1) / (wall_.rho[w] * wall_.rho[w]);
            wall_sr_[0][w] = inv2 * wall_stress_[w].xx;
            wall_sr_[1][w] = inv2 * wall_stress_[w].yy;
            wall_sr_[2][w] = inv2 * wall_stress_[w].xy;
        }
        // the pair sums into a (the walls' floor share into floor_f_), then the floor's Coulomb friction
        // (x: along the floor), gravity and the external acceleration
        floor_f_[0].resize(n);
        floor_f_[1].resize(n);
        auto source = [](const Set& set, const std::array<std::vector<Real>, Dim>& v,
                         const std::array<std::vector<Real>, 6>& sr) {
            return SoilStressSource<Real>{set.x[0].data(), set.x[1].data(), v[0].data(),  v[1].data(),
                                          set.m.data(),    set.rho.data(),  sr[0].data(), sr[1].data(),
                                          sr[2].data(),    sr[3].data(),    sr[4].data(), sr[5].data()};
        };
        soil_momentum_rate(kernel_, {static_cast<Real>(case_.soil.artificial_viscosity), wave_speed_, w_dx_},
                           source(soil_, soil_.v, soil_sr_), n, soil_cells_,
                           source(wall_, ghost_v_, wall_sr_), wall_.size(), wall_floor_.data(), wall_cells_,
                           soil_.a[0].data(), soil_.a[1].data(), floor_f_[0].data(), floor_f_[1].data());
#pragma omp parallel for schedule(static) if (n > kWallParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            const Real ax = soil_.a[0][i] + coulomb_floor_friction(soil_.v[0][i], floor_f_[0][i],
                                                                   floor_f_[1][i], floor_tan_, step_dt_);
            soil_.a[0][i] = ax + gravity_[0] + (external_a_[0].empty() ? Real(0) : external_a_[0][i]);
            soil_.a[1][i] =
                soil_.a[1][i] + gravity_[1] + (external_a_[1].empty() ? Real(0) : external_a_[1][i]);
            if (side_walls_.active()) {
                const Real f = side_walls_.damping(soil_.v[0][i], soil_.v[1][i], state_.stress[i].zz,
                                                   soil_.rho[i], step_dt_);
                soil_.a[0][i] -= f * soil_.v[0][i];
                soil_.a[1][i] -= f * soil_.v[1][i];
            }
        }
    }

    CaseSpec case_;
    Kernel kernel_;
    DruckerPrager<Real> model_;
    Vec<Dim, Real> gravity_;
    Real bulk_density_;
    Real buoyant_fraction_; ///< 1 - rho~_l / rho~_s when submerged (the effective stress carries the buoyant
                            ///< weight), else 1
    bool free_slip_;
    bool gate_free_slip_; ///< the same for the gate (gate.wall_condition)
    Real basal_tan_;
    Real floor_tan_; ///< Coulomb coefficient of the floor on each soil particle (floor_friction), 0 = none
    SideWallFriction<Real> side_walls_; ///< the tank's side walls out of the plane (soil.side_wall_friction)
    bool critical_state_;
    bool rate_dependent_;           ///< soil.rate_dependence = viscous_number
    ViscousRheology<Real> rheology_; ///< mu(I_v), phi_eq(I_v) (viscous_rheology.hpp)
    bool packing_dilatancy_; ///< psi from the packing rho / rho~_s, not from the state of Eq. (8)
    Real initial_packing_, inv_grain_density_;
    CriticalStateDilatancy<Real> dilatancy_;
    Real wave_speed_ = 0, w_dx_ = 1;
    TimeStepCriteria<Real> criteria_;
    CellGrid<Dim, Real> grid_;
    Set soil_, wall_;
    SoilState<Real> state_;
    std::vector<Tensor> wall_stress_;
    std::array<std::vector<Real>, Dim> ghost_v_;
    std::vector<VelocityGradient<2, Real>> L_;
    std::array<std::vector<Real>, Dim> external_a_;
    std::vector<Real> soil_volume_, wall_volume_; ///< m / rho, per step
    std::vector<Real> wall_floor_;                ///< 1 for floor wall particles, else 0, per step
    std::array<std::vector<Real>, Dim> floor_f_;  ///< the floor's share of each soil particle's wall force
    std::array<std::vector<Real>, 6> soil_sr_,
        wall_sr_; ///< sigma/rho^2 (xx, yy, xy) and R (xx, yy, xy), per step
    CellList<Dim, Real> soil_cells_, wall_cells_;
    std::int64_t gate_id0_ = 0;
    bool gate_in_place_ = false, gate_lifting_ = false;
    double time_ = 0.0;
    long steps_ = 0;
    Real last_dt_ = 0;
    Real step_dt_ = 0; ///< the step in progress (caps the floor friction so it cannot reverse a slip)
};

} // namespace granval::sph
