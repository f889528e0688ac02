#pragma once
// The WCSPH solver for water in a tank, one time step read as the algorithm:
//   time step -> half kick -> drift positions -> neighbours (one cell list, reorders the fluid) ->
//   continuity at the drift's midpoint -> drift density -> equation of state -> wall pressure and ghost
//   velocity -> acceleration (viscous terms on the predicted velocity) -> half kick.
// Second order in time (integrator.hpp).
// Physics lives in the model headers; this class only orders them.
#include "granval/sph/base/integrator.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/time_step.hpp"
#include "granval/sph/io/setup.hpp"
#include "granval/sph/operators/wall_boundary.hpp"
#include "granval/sph/operators/wcsph.hpp"
#include "granval/sph/solvers/parameters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace granval::sph {

template <int Dim, class Real, class Kernel>
class WaterSolver {
public:
    using Set = ParticleSet<Dim, Real>;
    using Integrator = KickDriftKick<Dim, Real>;

    /// The water of a case (solver_inputs(), io/case.hpp).
    explicit WaterSolver(const SolverInputs& in) : WaterSolver(in.tank, in.water) {}
    WaterSolver(const TankParameters& tank, const WaterParameters& w)
        : tank_(tank), water_(w), kernel_{static_cast<Real>(tank.smoothing_ratio * tank.dx)},
          params_{{static_cast<Real>(w.density), static_cast<Real>(w.sound_speed),
                   static_cast<Real>(w.eos_gamma)},
                  static_cast<Real>(w.dynamic_viscosity),
                  static_cast<Real>(w.artificial_viscosity),
                  static_cast<Real>(w.density_diffusion)},
          gravity_{{Real(0), static_cast<Real>(-tank.gravity)}}, wall_condition_(w.wall_condition) {
        criteria_.cfl = static_cast<Real>(w.cfl);
        wall_state_.volume = static_cast<Real>(std::pow(tank.dx, Dim));
        grid_ = tank_grid<Dim, Real>(tank, kernel_.support());
    }

    WaterSolver(const WaterSolver&) = delete; // the cell lists point at grid_
    WaterSolver& operator=(const WaterSolver&) = delete;

    /// Lays out the initial particles and evaluates the rates at t = 0.
    void initialise() {
        fluid_ = Set{};
        wall_ = Set{};
        build_particles(tank_, water_, params_.eos, fluid_, wall_);
        prepare(true);
    }

    /// After fluid fields were restored from a checkpoint (x, v, rho, m, id, a, drho), rebuilds the rest.
    void prepare_restart() { prepare(false); }

private:
    void prepare(bool evaluate) {
        if (wall_.size() == 0) {
            Set scratch;
            build_particles(tank_, water_, params_.eos, scratch, wall_);
        }
        wall_cells_.build(grid_, wall_);
        fluid_cells_.build(grid_, fluid_);
        // Pressure and the wall state (pressure, density, mass) follow from the restored positions and
        // densities; the restored acceleration and density rate are kept, since they were evaluated with the
        // step's predicted velocity and at its midpoint (integrator.hpp), which the restored state no longer
        // holds.
        update_pressure(params_.eos, fluid_);
        extrapolate_wall_state(kernel_, params_.eos, gravity_, wall_condition_, wall_, wall_state_, fluid_,
                               fluid_cells_);
        if (evaluate) accelerate();
    }

public:
    /// Advances by one step of at most max_dt; returns the step taken.
    Real step(Real max_dt) {
        const Real dt = std::min(stable_dt(), max_dt);
        Integrator::kick(fluid_, Real(0.5) * dt);
        Integrator::drift_positions(fluid_, dt);
        fluid_cells_.build(grid_, fluid_);
        {
            // Continuity at the drift's midpoint: x_{n+1} - dt/2 v_{n+1/2}, rho_n + dt/2 drho_{n-1/2}.
            const ShiftedField x(fluid_.x, fluid_.v, Real(-0.5) * dt, vector_scratch_);
            const ShiftedField rho(fluid_.rho, fluid_.drho, Real(0.5) * dt, scalar_scratch_);
            fluid_q_.update(fluid_);
            compute_density_rate(kernel_, params_, gravity_, fluid_, fluid_q_, fluid_cells_, wall_,
                                 wall_cells_);
        }
        Integrator::drift_density(fluid_, dt);
        {
            // The viscous terms on the predicted v_{n+1/2} + dt/2 a_n.
            const ShiftedField v(fluid_.v, fluid_.a, Real(0.5) * dt, vector_scratch_);
            update_forces();
        }
        Integrator::kick(fluid_, Real(0.5) * dt);
        time_ += static_cast<double>(dt);
        ++steps_;
        last_dt_ = dt;
        return dt;
    }

    /// Damped settling from t = -duration to t = 0 (dynamic relaxation): after each step the velocities are
    /// multiplied by exp(-dt / tau), tau = duration / 20; at t = 0 they are zeroed and the clock reads 0.
    /// The steps taken are counted.
    void relax(double duration) {
        if (!(duration > 0.0)) return;
        damped_relaxation(duration, time_, {&fluid_}, [this](Real max_dt) { return step(max_dt); });
        time_ = 0.0;
    }

    /// The largest step the CFL, viscous, force and density-diffusion criteria allow at the current state.
    [[nodiscard]] Real stable_dt() const {
        const auto [vmax, amax] = max_speed_and_acceleration(fluid_);
        const auto lim = criteria_.limits(kernel_.h, params_.eos.sound_speed, vmax,
                                          params_.dynamic_viscosity / params_.eos.reference_density, amax);
        return std::min(lim.min(), density_diffusion_limit(kernel_.h, params_.eos.sound_speed,
                                                           params_.density_diffusion));
    }

    /// First non-finite field of the fluid, as text naming the particle; empty when all are finite.
    [[nodiscard]] std::string find_non_finite() const { return find_non_finite_particle(fluid_, "fluid"); }

    [[nodiscard]] double time() const { return time_; }
    void set_time(double t, long steps) {
        time_ = t;
        steps_ = steps;
    }
    [[nodiscard]] long steps() const { return steps_; }
    [[nodiscard]] Real last_dt() const { return last_dt_; }
    [[nodiscard]] Set& fluid() { return fluid_; }
    [[nodiscard]] const Set& fluid() const { return fluid_; }
    [[nodiscard]] const Set& wall() const { return wall_; }
    [[nodiscard]] const Kernel& kernel() const { return kernel_; }
    [[nodiscard]] const CellList<Dim, Real>& fluid_cells() const { return fluid_cells_; }
    [[nodiscard]] const WcsphParameters<Real>& parameters() const { return params_; }

private:
    /// Pressure, wall state and acceleration at the current positions and densities.
    void update_forces() {
        update_pressure(params_.eos, fluid_);
        extrapolate_wall_state(kernel_, params_.eos, gravity_, wall_condition_, wall_, wall_state_, fluid_,
                               fluid_cells_);
        accelerate();
    }

    void accelerate() {
        fluid_q_.update(fluid_);
        wall_q_.update(wall_);
        compute_acceleration(kernel_, params_, gravity_, fluid_, fluid_q_, fluid_cells_, wall_, wall_q_,
                             wall_state_, wall_cells_);
    }

    TankParameters tank_;
    WaterParameters water_;
    Kernel kernel_;
    WcsphParameters<Real> params_;
    Vec<Dim, Real> gravity_;
    WallCondition wall_condition_;
    TimeStepCriteria<Real> criteria_;
    CellGrid<Dim, Real> grid_;
    Set fluid_, wall_;
    WallState<Dim, Real> wall_state_;
    PairQuotients<Real> fluid_q_, wall_q_;
    CellList<Dim, Real> fluid_cells_, wall_cells_;
    std::array<std::vector<Real>, Dim> vector_scratch_; ///< ShiftedField's storage
    std::vector<Real> scalar_scratch_;
    double time_ = 0.0;
    long steps_ = 0;
    Real last_dt_ = 0;
};

} // namespace granval::sph
