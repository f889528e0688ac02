#pragma once
// The two-fluid solver of a submerged granular column (Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307,
// sections IV-V; docs/models.md "Two-fluid mixture"): a soil skeleton (SoilSolver, Drucker-Prager on the
// effective stress) and its pore water (WCSPH on apparent densities) in one tank, coupled by the
// interaction force of Eq. (13), f_s = -phi_s grad p + C_d (v_l - v_s), f_l = -f_s.
//
// One time step read as the algorithm:
//   dt -> water: half kick, drift, cell list -> soil: n sub-steps of dt/n (half kick, drift, cell list,
//   stress update and solid fraction of Eq. 8, and but for the last one forces and half kick) -> volume
//   fractions: phi_s at every water particle from the soil -> water continuity -> intrinsic water density and
//   Tait pressure -> water walls -> buoyancy on the soil -> accelerations -> half kick (both) -> Darcy drag
//   over dt (exact pairwise relaxation) -> clock.
//
// Soil sub-steps (sph.soil_substeps, docs/models.md). The skeleton is far stiffer than the pore water: at
// Table I's E its P-wave speed is 383 m/s against the water's c0 = 120 m/s, so its CFL limit is 3.2x shorter.
// The water takes its own step (or a little less) and the soil n sub-steps, each within the soil's limit at
// the start of the step: n = floor or ceil of the ratio of the limits, whichever costs less (plan_substeps,
// time_step.hpp; 3 at E = 150 MPa and dx = 1.25 or 5 mm), which halves the wall time of a simulated second.
// The first n - 1 sub-steps feel the buoyancy of the water's last pressure field (it changes on the
// pore-pressure diffusion time, 4 ms, against a step of 2.5 us), the drag acts once per water step, and the
// water's step is held below half the drag's relaxation time at the initial packing unless the soil's own
// limit is longer (the split drag then errs by at most 2.1 % on the drainage velocity; docs/models.md).
//
// Volume fractions. Water and soil particles both carry APPARENT (partial) densities rho = phi rho~, so each
// particle's volume m / rho is the mixture volume it stands for (dx^2 at the start, in and outside the
// column alike; inside, water and soil particles overlap one to one as in the authors' code). The solid
// fraction seen by water particle i is the soil's solid fraction interpolated at x_i and normalised by the
// soil's coverage of that point (mixture_fraction.hpp),
//     phi_s(x_i) = (sum_k V_k phi_k W_ik + V_w sum_w phi_w W_iw) / max(sum_k V_k W_ik + V_w sum_w chi_w W_iw,
//                  0.8 S0),   phi_l,i = 1 - phi_s(x_i)
// (k soil, w tank walls, S0 the full lattice's kernel sum): inside the column the Shepard average of the
// grains' phi_k, blind to where the water particle sits among the soil particles; at the column's surface it
// falls with the soil's coverage to 0 over one support. V_k = m_k/rho_k and phi_k the soil particle's packing
// rho_k / rho~_s (fluid.volume_fraction = kinematic, the default: the grains' real volume, so both phases
// conserve volume and dilatancy acts through the flow rule) or its dilatancy state of Eq. (8)
// (dilatancy_state, the authors' code); the tank-wall particles carry the soil's coverage chi_w of the
// mixture next to them and its packing there (so the floor does not truncate the sums, and continuous as soil
// comes and goes). The same field gives the initial water masses (m_i = phi_l,i rho~_H(y_i) dx^2) and acts
// for the whole run, so the initial state is exactly hydrostatic. The pore water's intrinsic density is
// rho~_i = rho_i / phi_l,i and the Tait equation acts on it: compaction of a loose column raises rho~ and the
// pore pressure, dilation of a dense one lowers them (the paper's "pore-pressure feedback"), and Darcy flow
// relaxes them.
//
// Water (acts on: water; from: water, tank walls):
//   continuity  drho_i/dt = rho_i sum_j V_j (v_i - v_j).grad W_ij                (V_j = m_j / rho_j)
//               - phi_l,i delta h c0 sum_j V_j 2 (rho~_j - rho~_i - rho~^H_ji) F_ij    (delta-SPH on the
//               intrinsic density, smooth across the column's surface, Fourtakas et al. 2019 correction)
//   momentum    dv_i/dt = -sum_j m~_j (p_i/rho~_i^2 + p_j/rho~_j^2 + Pi_ij) grad W_ij + viscous + g
//               with m~_j = rho~_j V_j: the WCSPH operator on intrinsic fields, = -grad p / rho~_i, which is
//               -phi_l grad p / rho_l: the fluid's pressure force plus the reaction +phi_s grad p of Eq.
//               (13).
//   walls       Adami et al. 2012 on intrinsic densities (p_w from sum p W + g . sum rho~ r W), V_w = dx^2,
//               and Monaghan's (1994) short-range repulsion: the drag drags pore water into the walls, where
//               its pressure falls instead of rising (models/wall_repulsion.hpp).
// Soil: SoilSolver with the effective stress initialised from the buoyant weight, and the buoyancy
//   -grad p / rho~_s (models/buoyancy.hpp: exact for linear pressure fields) as its external acceleration.
// Drag (models/darcy_drag.hpp; the pair pass in pairwise_drag.hpp): every overlapping soil-water pair
//   (k, j) exchanges over dt the momentum
//   J_kj = V_k V_j W_kj m*_kj (1 - exp(-dt/tau_kj)) (v_j - v_k),  m* = rho_s rho_l / (rho_s + rho_l),
//   1/tau = C_d (1/rho_s + 1/rho_l), C_d = phi_l,k^2 rho~_j g / k (Eq. 14, phi_l,k = 1 - rho_k/rho~_s the
//   porosity of the pack at the grains): +J to the soil particle, -J to
//   the water particle, so the total momentum is conserved to round-off; for dt << tau it is Eq. (13)'s
//   C_d (v_l - v_s) dt, for dt >> tau it takes both phases to their common velocity without overshoot, so
//   the time step is not limited by the drag (k = 5e-5 m/s in glycerine solution).
// The gate holds the soil only; the water is at rest and hydrostatic on both of its sides before t = 0.
#include "granval/core/error.hpp"
#include "granval/sph/base/integrator.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/time_step.hpp"
#include "granval/sph/io/setup.hpp"
#include "granval/sph/models/buoyancy.hpp"
#include "granval/sph/models/darcy_drag.hpp"
#include "granval/sph/models/tait.hpp"
#include "granval/sph/operators/mixture_fraction.hpp"
#include "granval/sph/operators/pairwise_drag.hpp"
#include "granval/sph/operators/pore_pressure.hpp"
#include "granval/sph/operators/pressure_fit.hpp"
#include "granval/sph/operators/wcsph.hpp"
#include "granval/sph/solvers/soil_solver.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <string>
#include <utility>
#include <vector>

namespace granval::sph {

/// Most soil sub-steps per water step when sph.soil_substeps = 0 (automatic).
inline constexpr int kMaxSoilSubsteps = 32;
/// Longest water step, in drag relaxation times, that sub-stepping may take (TwoFluidSolver::step).
inline constexpr double kSubstepDragFraction = 0.5;
/// Cost of a soil sub-step per soil particle over the cost of the rest of a step per water particle (the
/// water, the drag, the fractions and the buoyancy): 2.5, measured on water_loose at dx = 1.25 mm (a lockstep
/// step 5.0 ms, the soil's part 1.7 ms of it; docs/benchmarks.md, "Figures behind constants in the code").
/// It only picks between two sub-step counts that are both stable.
inline constexpr double kSoilStepCost = 2.5;

/// Law: the skeleton's constitutive law (SoilSolver).
template <int Dim, class Real, class Kernel, class Law = DruckerPragerSkeleton<Real>>
class TwoFluidSolver {
public:
    static_assert(Dim == 2, "the two-fluid solver is plane strain");
    using Set = ParticleSet<Dim, Real>;
    using Integrator = KickDriftKick<Dim, Real>;

    /// The paper's skeleton law with the case's parameters.
    explicit TwoFluidSolver(const SolverInputs& in) requires std::same_as<Law, DruckerPragerSkeleton<Real>>
        : TwoFluidSolver(in, Law(skeleton_law_input<Real>(in.soil))) {}
    /// Any skeleton law (ConstitutiveLaw).
    TwoFluidSolver(const SolverInputs& in, Law law)
        : tank_(in.tank), water_params_(in.water), pore_(in.pore),
          soil_(in.tank, in.soil, std::move(law)), kernel_{static_cast<Real>(in.tank.smoothing_ratio *
                                                                             in.tank.dx)},
          eos_{static_cast<Real>(in.water.density), static_cast<Real>(in.water.sound_speed),
               static_cast<Real>(in.water.eos_gamma)},
          wcsph_{eos_, static_cast<Real>(in.water.dynamic_viscosity),
                 static_cast<Real>(in.water.artificial_viscosity),
                 static_cast<Real>(in.water.density_diffusion)},
          gravity_{{Real(0), static_cast<Real>(-in.tank.gravity)}},
          drag_(DarcyDrag<Real>::from(static_cast<Real>(in.pore.hydraulic_conductivity))),
          grain_density_(static_cast<Real>(in.soil.density)),
          viscosity_(static_cast<Real>(in.water.dynamic_viscosity)),
          column_solid_fraction_(static_cast<Real>(in.soil.solid_fraction)),
          no_slip_(in.water.wall_condition != WallCondition::FreeSlip),
          kinematic_fraction_(in.pore.volume_fraction == VolumeFraction::kinematic) {
        const TankParameters& c = in.tank;
        criteria_.cfl = static_cast<Real>(in.water.cfl);
        wcsph_.wall_repulsion =
            WallRepulsion<Real>::monaghan(in.water.wall_repulsion, c.gravity, in.water.surface, c.dx);
        {
            const Real phi_s = column_solid_fraction_, phi_l = Real(1) - phi_s;
            const Real rho_l = static_cast<Real>(in.water.density);
            drag_time_ = drag_relaxation_time(phi_s * grain_density_, phi_l * rho_l,
                                              drag_.coefficient(phi_l, rho_l, static_cast<Real>(c.gravity)));
        }
        volume0_ = static_cast<Real>(c.dx * c.dx);
        full_sum_ = static_cast<Real>(full_lattice_sum(kernel_, c.dx));
        wall_state_.volume = volume0_;
        grid_ = tank_grid<Dim, Real>(c, kernel_.support());
    }
    TwoFluidSolver(const TwoFluidSolver&) = delete;
    TwoFluidSolver& operator=(const TwoFluidSolver&) = delete;

    /// Soil column with its buoyant geostatic stress, water layer and tank walls; the water masses follow
    /// from the soil's solid fraction (header comment), so the water starts exactly hydrostatic.
    void initialise() {
        soil_.initialise();
        water_ = Set{};
        wall_ = Set{};
        build_particles(tank_, water_params_, eos_, water_, wall_);
        water_.name = "water";
        wall_.name = "water_wall";
        wall_volume_.assign(wall_.size(), volume0_);
        wall_cells_.build(grid_, wall_);
        water_cells_.build(grid_, water_);
        wall_mixture_volumes(water_);
        mixture_fractions();
        for (std::size_t i = 0; i < water_.size(); ++i) {
            water_.rho[i] *= phi_l_[i]; // hydrostatic intrinsic density x phi_l
            water_.m[i] = water_.rho[i] * volume0_;
        }
        update_forces();
    }

    /// Removes or starts lifting the gate at t = 0 (the soil's).
    void release() {
        soil_.release();
        update_forces();
    }

    /// Damped settling of both phases from t = -duration to t = 0 (as WaterSolver::relax), then zero
    /// velocity.
    void relax(double duration) {
        if (!(duration > 0.0)) return;
        damped_relaxation(duration, time_, {&soil_.soil(), &water_},
                          [this](Real max_dt) { return step(max_dt); });
        soil_.reset_history();
    }

    /// Advances by one step of at most max_dt; returns the step taken. The water takes one step of dt and
    /// the soil n sub-steps of dt / n inside it (sph.soil_substeps; header comment).
    Real step(Real max_dt) {
        const Real soil_dt = soil_.stable_dt();
        // Sub-steps never stretch the water's step past half the drag's relaxation time (unless the soil's
        // own limit is longer): the split drag's error on the drainage velocity, (x/2) coth(x/2) - 1 ~ x^2 /
        // 12 for x = dt / tau, stays at or below 2.1 % (header comment). In lockstep the cap cannot bind.
        const Real target =
            std::min({water_stable_dt(), max_dt,
                      std::max(soil_dt, static_cast<Real>(kSubstepDragFraction) * drag_time_)});
        const auto [n, dt] = plan_substeps(
            target, soil_dt, pore_.soil_substeps > 0 ? pore_.soil_substeps : kMaxSoilSubsteps,
            static_cast<double>(water_.size()), static_cast<double>(soil_.soil().size()), kSoilStepCost);
        const Real sub_dt = dt / static_cast<Real>(n);
        Integrator::kick(water_, Real(0.5) * dt);
        Integrator::drift_positions(water_, dt);
        water_cells_.build(grid_, water_);
        // All but the last soil sub-step see the buoyancy of the last water step (the water pressure is
        // that of t, the soil's positions move by less than v dt); the last one takes the new one.
        for (int k = 0; k < n; ++k) {
            soil_.begin_step(sub_dt);
            soil_.update_state(sub_dt);
            if (k + 1 < n) soil_.end_step(sub_dt);
        }
        time_ += static_cast<double>(dt); // the state below is that of t + dt
        mixture_fractions();              // at the drifted positions, with the soil's new solid fractions
        intrinsic_density();
        water_density_rate();
        Integrator::drift_density(water_, dt);
        update_forces_after_soil_state();
        soil_.end_step(sub_dt);
        Integrator::kick(water_, Real(0.5) * dt);
        exchange_drag(dt);
        ++steps_;
        last_dt_ = dt;
        last_substeps_ = n;
        return dt;
    }

    /// The water's acoustic, viscous and force limits.
    [[nodiscard]] Real water_stable_dt() const {
        const auto [vmax, amax] = max_speed_and_acceleration(water_);
        const Real nu = viscosity_ / eos_.reference_density;
        return criteria_.limits(kernel_.h, eos_.sound_speed, vmax, nu, amax).min();
    }

    /// Soil sub-steps per water step of the last step (1 = lockstep).
    [[nodiscard]] int last_substeps() const { return last_substeps_; }

    /// First non-finite field of either phase, as text naming the particle; empty when all are finite.
    [[nodiscard]] std::string find_non_finite() const {
        if (std::string s = soil_.find_non_finite(); !s.empty()) return s;
        return find_non_finite_particle(water_, "water");
    }

    /// Excess pore pressure p - rho~_0 g (water_level - y) of water particle i (Pa): the pressure above that
    /// of clear water at rest at the same depth (docs/models.md sec. 6, "Excess pore pressure").
    [[nodiscard]] Real excess_pressure(std::size_t i) const { return clear_water().excess(water_, i); }

    /// rho~_0 g (water_level - y): the pressure of clear water at rest at height y (Pa).
    [[nodiscard]] Real clear_water_pressure(Real y) const { return clear_water().pressure(y); }

    /// Statistics over the water particles inside the granular mass: where the interpolated solid fraction
    /// is at least half the column's initial one (pore_pressure.hpp).
    [[nodiscard]] PorePressureSummary pore_pressure_summary() const {
        return summarise_pore_pressure(water_, phi_l_, Real(0.5) * column_solid_fraction_, clear_water(),
                                       soil_.soil(), grain_density_);
    }

    /// Shepard interpolation of the water's excess pore pressure at a point (NaN where no water is near).
    [[nodiscard]] double excess_pressure_at(double px, double py) const {
        return sph::excess_pressure_at(px, py, water_, water_cells_, kernel_, clear_water());
    }

    [[nodiscard]] double time() const { return time_; }
    [[nodiscard]] long steps() const { return steps_; }
    [[nodiscard]] Real last_dt() const { return last_dt_; }
    [[nodiscard]] Set& soil() { return soil_.soil(); }
    [[nodiscard]] const Set& soil() const { return soil_.soil(); }
    /// The soil's walls (tank and gate): what the soil snapshot draws as "wall".
    [[nodiscard]] const Set& wall() const { return soil_.wall(); }
    [[nodiscard]] const SoilState<Real>& state() const { return soil_.state(); }
    [[nodiscard]] SoilState<Real>& state() { return soil_.state(); }
    [[nodiscard]] const SoilSolver<Dim, Real, Kernel, Law>& soil_solver() const { return soil_; }
    [[nodiscard]] Set& water() { return water_; }
    [[nodiscard]] const Set& water() const { return water_; }
    [[nodiscard]] const Set& water_wall() const { return wall_; }
    /// phi_l of every water particle (indexed like water()).
    [[nodiscard]] const std::vector<Real>& fluid_fraction() const { return phi_l_; }
    /// Pore pressure and its gradient at every soil particle (indexed like soil()), from the last force
    /// update.
    [[nodiscard]] const std::vector<Real>& soil_pore_pressure() const { return soil_p_; }
    [[nodiscard]] const std::array<std::vector<Real>, Dim>& soil_pore_pressure_gradient() const {
        return soil_grad_p_;
    }
    [[nodiscard]] const Kernel& kernel() const { return kernel_; }
    [[nodiscard]] const TaitEquationOfState<Real>& eos() const { return eos_; }
    [[nodiscard]] Real hydraulic_conductivity() const { return drag_.hydraulic_conductivity; }
    /// Adds the complete state to a checkpoint: the soil's (SoilSolver::save), the water set, the filtered
    /// water fractions and the clock. The tank walls of the water are rebuilt from the case on restore.
    template <class Checkpoint>
    void save(Checkpoint& ck) const {
        soil_.save(ck);
        ck.sets.push_back(water_);
        ck.fields["water_phi_filter"] = std::vector<double>(phi_by_id_.begin(), phi_by_id_.end());
        ck.fields["two_fluid_clock"] = {time_, static_cast<double>(steps_), static_cast<double>(last_dt_),
                                        phi_time_};
    }

    template <class Checkpoint>
    void restore(const Checkpoint& ck) {
        soil_.restore(ck);
        water_ = Set{};
        for (const Set& set : ck.sets)
            if (set.name == "water") water_ = set;
        if (water_.size() == 0) throw Error("checkpoint: no particle set 'water'");
        Set scratch;
        wall_ = Set{};
        build_particles(tank_, water_params_, eos_, scratch, wall_);
        wall_.name = "water_wall";
        wall_volume_.assign(wall_.size(), volume0_);
        wall_cells_.build(grid_, wall_);
        water_cells_.build(grid_, water_);
        wall_mixture_volumes(scratch); // the initial water lattice, as initialise() had it
        const auto phi = ck.fields.find("water_phi_filter");
        const auto clock = ck.fields.find("two_fluid_clock");
        if (phi == ck.fields.end() || clock == ck.fields.end() || clock->second.size() != 4)
            throw Error("checkpoint: the two-fluid state (water_phi_filter, two_fluid_clock) is missing");
        phi_by_id_.assign(phi->second.begin(), phi->second.end());
        time_ = clock->second[0];
        steps_ = static_cast<long>(clock->second[1]);
        last_dt_ = static_cast<Real>(clock->second[2]);
        phi_time_ = clock->second[3];
        // The fractions, intrinsic densities and pressures of the restored positions (for outputs before the
        // first step); the restored accelerations are kept, as evaluated with v_{n+1/2}.
        mixture_fractions();
        intrinsic_state();
    }

    /// Recomputes fractions and forces after fields were edited (tests).
    void refresh() {
        water_cells_.build(grid_, water_);
        soil_.refresh();
        update_forces();
    }
    /// Sets the water pressure field directly (tests: an exact hydrostatic field) and refreshes walls and
    /// buoyancy from it, without the equation of state.
    template <class F>
    void impose_pressure(F&& pressure_of) {
        for (std::size_t i = 0; i < water_.size(); ++i)
            water_.p[i] = pressure_of(water_.x[0][i], water_.x[1][i]);
        water_wall_state();
        buoyancy();
    }
    /// Applies the drag step alone over dt (tests: momentum conservation).
    void drag_step(Real dt) { exchange_drag(dt); }

private:
    [[nodiscard]] ClearWater<Real> clear_water() const {
        return {eos_.reference_density, static_cast<Real>(tank_.gravity),
                static_cast<Real>(pore_.water_level)};
    }

    void update_forces() {
        mixture_fractions();
        intrinsic_state();
        water_wall_state();
        buoyancy();
        soil_.refresh();
        water_acceleration();
    }

    /// As update_forces, inside a step, after the density drift (phi_l is that of the drifted positions,
    /// computed in step()); the soil's own end_step() evaluates its forces after this.
    void update_forces_after_soil_state() {
        intrinsic_state();
        water_wall_state();
        buoyancy();
        water_acceleration();
    }

    /// S_w of every water wall particle from a water lattice (the initial positions, volumes dx^2): the
    /// denominator of the walls' solid fraction (mixture_fraction.hpp).
    void wall_mixture_volumes(Set& lattice) {
        CellList<Dim, Real> cells;
        cells.build(grid_, lattice);
        const std::vector<Real> volume(lattice.size(), volume0_);
        const FractionSource<Real> src{
            lattice.x[0].data(), lattice.x[1].data(), volume.data(), nullptr, lattice.size(), &cells};
        const auto kernel_at = kernel_.evaluator();
        wall_mixture_.resize(wall_.size());
        for (std::size_t w = 0; w < wall_.size(); ++w)
            wall_mixture_[w] = wall_mixture_volume(kernel_at, wall_.x[0][w], wall_.x[1][w], src);
    }

    /// The solid fraction soil particle k lends the mixture: its packing rho_k / rho~_s (kinematic: the
    /// volume the grains really take), or its dilatancy state (the authors' code).
    [[nodiscard]] Real solid_fraction_of(std::size_t k, const std::vector<Real>& state) const {
        return kinematic_fraction_ ? soil_.soil().rho[k] / grain_density_ : state[k];
    }

    /// phi_w and chi_w at the tank walls (the soil's next to them, mixture_fraction.hpp), then phi_l of every
    /// water particle (mixture_fraction.hpp), filtered in time. One parallel region; the water loop is
    /// scheduled dynamically because only the water near the soil has work (every particle's result is its
    /// own, so the schedule does not change it).
    void mixture_fractions() {
        const Set& s = soil_.soil();
        const auto& phi = soil_.state().solid_fraction;
        const CellList<Dim, Real>& soil_cells = soil_.cells();
        const std::size_t ns = s.size(), nw = wall_.size(), n = water_.size();
        soil_volume_.resize(ns);
        soil_solid_volume_.resize(ns);
        wall_phi_.resize(nw);
        wall_cover_.resize(nw);
        phi_l_.resize(n);
        const Real floor = static_cast<Real>(pore_.min_fluid_fraction);
        // Each water particle's phi_l relaxes towards the value the soil gives with time constant tau_phi
        // (exact exponential over the time since the last call): a low-pass filter of the particle-scale
        // noise of the soil's positions, which the stiff water would otherwise turn into pressure noise.
        const bool first = phi_by_id_.empty();
        if (first) {
            phi_by_id_.assign(n, Real(1));
            phi_time_ = time_;
        }
        const Real tau = static_cast<Real>(pore_.fraction_relaxation_time);
        const Real keep =
            tau > Real(0)
                ? static_cast<Real>(std::exp(-std::max(0.0, time_ - phi_time_) / static_cast<double>(tau)))
                : Real(0);
        phi_time_ = time_;
        const FractionSource<Real> soil_src{
            s.x[0].data(), s.x[1].data(), soil_solid_volume_.data(), soil_volume_.data(), ns, &soil_cells};
        const FractionSource<Real> walls{
            wall_.x[0].data(), wall_.x[1].data(), wall_phi_.data(), wall_cover_.data(), nw, &wall_cells_};
        const auto kernel_at = kernel_.evaluator();
#pragma omp parallel if (n > kSoilParallelThreshold)
        {
#pragma omp for schedule(static)
            for (std::size_t k = 0; k < ns; ++k) {
                soil_volume_[k] = s.m[k] / s.rho[k];
                soil_solid_volume_[k] = soil_volume_[k] * solid_fraction_of(k, phi); // V_k phi_k
            }
#pragma omp for schedule(static)
            for (std::size_t w = 0; w < nw; ++w) {
                const auto f =
                    wall_solid_fraction(kernel_at, wall_.x[0][w], wall_.x[1][w], soil_src, wall_mixture_[w]);
                wall_phi_[w] = f.solid;
                wall_cover_[w] = f.coverage;
            }
#pragma omp for schedule(dynamic, 128)
            for (std::size_t i = 0; i < n; ++i) {
                const Real phi_l = fluid_fraction_at(kernel_at, water_.x[0][i], water_.x[1][i], soil_src,
                                                     walls, volume0_, full_sum_, floor);
                Real& state = phi_by_id_[static_cast<std::size_t>(water_.id[i])];
                if (first) state = phi_l;
                state = phi_l + (state - phi_l) * keep;
                phi_l_[i] = state;
            }
        }
    }

    /// rho~ = rho / phi_l and V = m / rho of every water particle.
    void intrinsic_density() {
        const std::size_t n = water_.size();
        rho_t_.resize(n);
        volume_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            rho_t_[i] = water_.rho[i] / phi_l_[i];
            volume_[i] = water_.m[i] / water_.rho[i];
        }
    }

    /// As intrinsic_density, with the Tait pressure of rho~ and the momentum loop's per-particle sources
    /// 1/rho~, p/rho~^2 and m~ = rho~ V (water_acceleration), in one pass.
    void intrinsic_state() {
        const std::size_t n = water_.size();
        rho_t_.resize(n);
        volume_.resize(n);
        P_.resize(n);
        inv_.resize(n);
        mt_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            rho_t_[i] = water_.rho[i] / phi_l_[i];
            volume_[i] = water_.m[i] / water_.rho[i];
            water_.p[i] = eos_.pressure(rho_t_[i]);
            inv_[i] = Real(1) / rho_t_[i];
            P_[i] = water_.p[i] * inv_[i] * inv_[i];
            mt_[i] = rho_t_[i] * volume_[i];
        }
    }

    /// Adami et al. 2012 on the intrinsic density (wall_boundary.hpp with rho~): p_w from sum p W + g . sum
    /// rho~ r W, clamped at 0; the walls carry rho~_w from the equation of state, m_w = rho~_w V_w and the
    /// ghost velocities of the viscous terms.
    void water_wall_state() {
        extrapolate_wall_state(kernel_, eos_, gravity_,
                               no_slip_ ? WallCondition::NoSlip : WallCondition::FreeSlip, wall_, wall_state_,
                               water_, water_cells_, rho_t_.data());
    }

    /// Pore pressure and its gradient at every soil particle (linear least-squares fit of the water and wall
    /// pressures about the clear-water hydrostatic one, pressure_fit.hpp), and the buoyancy -grad p / rho~_s
    /// as the soil's external acceleration.
    void buoyancy() {
        const Set& s = soil_.soil();
        const std::size_t ns = s.size();
        auto& ext = soil_.external_acceleration();
        for (int d = 0; d < Dim; ++d) {
            ext[d].resize(ns);
            soil_grad_p_[d].resize(ns);
        }
        soil_p_.resize(ns);
        const auto kernel_at = kernel_.evaluator();
        const FitSource<Real> water{water_.x[0].data(), water_.x[1].data(), volume_.data(),
                                    water_.p.data(),    water_.size(),      &water_cells_};
        const FitSource<Real> walls{wall_.x[0].data(), wall_.x[1].data(), wall_volume_.data(),
                                    wall_.p.data(),    wall_.size(),      &wall_cells_};
        // Dynamic: the soil next to the walls has twice the candidates (each particle's fit is its own).
#pragma omp parallel for schedule(dynamic, 64) if (ns > kSoilParallelThreshold)
        for (std::size_t k = 0; k < ns; ++k) {
            const Real xk = s.x[0][k], yk = s.x[1][k];
            const auto r = fit_pressure(kernel_at, xk, yk, clear_water_pressure(yk), {water, walls});
            if (!r.ok) { // no water around: no buoyancy (reported by the pore-pressure field as 0)
                soil_p_[k] = 0;
                for (int d = 0; d < Dim; ++d)
                    soil_grad_p_[d][k] = ext[d][k] = 0;
                continue;
            }
            soil_p_[k] = r.value;
            const Vec<Dim, Real> a = buoyancy_acceleration(r.gradient, grain_density_);
            for (int d = 0; d < Dim; ++d) {
                soil_grad_p_[d][k] = r.gradient[d];
                ext[d][k] = a[d];
            }
        }
    }

    /// Continuity on the apparent density with delta-SPH on the intrinsic one (header comment).
    void water_density_rate() {
        const std::size_t n = water_.size(), nw = wall_.size();
        const Real delta_term = Real(2) * wcsph_.density_diffusion * kernel_.h * eos_.sound_speed;
        diffusion_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i)
            diffusion_[i] = phi_l_[i] * delta_term / water_.rho[i];
        // drho_i = rho_i (sum_j V_j v_ij . grad W_ij - (phi_l,i delta_term / rho_i) sum_j V_j (rho~_j -
        // rho~_i - rho~^H_ji) F_ij); walls at rest with their volumes, no diffusion from walls.
        const detail::PairSource<Real> fsrc{water_.x[0].data(), water_.x[1].data(), water_.v[0].data(),
                                            water_.v[1].data(), rho_t_.data(),      volume_.data(),
                                            volume_.data()};
        const detail::PairSource<Real> wsrc{wall_.x[0].data(),
                                            wall_.x[1].data(),
                                            wall_.v[0].data(),
                                            wall_.v[1].data(),
                                            nullptr,
                                            wall_volume_.data(),
                                            nullptr};
        density_rate(kernel_, eos_, gravity_, fsrc, n, water_cells_, wsrc, nw, wall_cells_, water_.rho.data(),
                     diffusion_.data(), delta_term, water_.drho.data());
    }

    /// WCSPH momentum on intrinsic fields (header comment): wcsph.hpp's pair loop with the sources P =
    /// p/rho~^2, 1/rho~, m~ = rho~ V: pressure, Monaghan artificial viscosity, Morris laminar viscosity,
    /// gravity. Drag is applied separately (exchange_drag). P_, inv_ and mt_ are intrinsic_state()'s.
    void water_acceleration() {
        const std::size_t n = water_.size(), nw = wall_.size();
        wall_q_.update(wall_);
        const detail::PairSource<Real> fsrc{water_.x[0].data(), water_.x[1].data(), water_.v[0].data(),
                                            water_.v[1].data(), P_.data(),          inv_.data(),
                                            mt_.data()};
        const detail::PairSource<Real> wsrc{wall_.x[0].data(),
                                            wall_.x[1].data(),
                                            wall_state_.ghost_v[0].data(),
                                            wall_state_.ghost_v[1].data(),
                                            wall_q_.p_over_rho2.data(),
                                            wall_q_.inv_rho.data(),
                                            wall_.m.data()};
        momentum_rate(kernel_, wcsph_, gravity_, fsrc, n, water_cells_, wsrc, nw, wall_cells_,
                      water_.a[0].data(), water_.a[1].data());
    }

    /// Darcy drag over dt (pairwise_drag.hpp): every overlapping soil-water pair exchanges its exactly
    /// relaxed impulse, computed once from the velocities before the step.
    void exchange_drag(Real dt) {
        exchange_pairwise_drag(kernel_, drag_, grain_density_, static_cast<Real>(tank_.gravity), dt,
                               soil_.soil(), soil_volume_.data(), soil_.cells(), water_, volume_.data(),
                               rho_t_.data(), water_cells_, drag_scratch_,
                               pore_.drag_porosity == DragPorosity::water ? phi_l_.data() : nullptr);
    }

    TankParameters tank_;
    WaterParameters water_params_;
    PoreCoupling pore_;
    SoilSolver<Dim, Real, Kernel, Law> soil_;
    Kernel kernel_;
    TaitEquationOfState<Real> eos_;
    WcsphParameters<Real> wcsph_;
    Vec<Dim, Real> gravity_;
    DarcyDrag<Real> drag_;
    Real grain_density_, viscosity_;
    Real column_solid_fraction_; ///< phi_0 of the initial packing
    bool no_slip_;
    bool kinematic_fraction_;
    Real volume0_ = 0;
    Real full_sum_ = 1; ///< S0: the full lattice's kernel sum (mixture_fraction.hpp)
    TimeStepCriteria<Real> criteria_;
    CellGrid<Dim, Real> grid_;
    Set water_, wall_;
    CellList<Dim, Real> water_cells_, wall_cells_;
    std::vector<Real> phi_l_, rho_t_, volume_, soil_volume_, soil_solid_volume_, wall_phi_, wall_cover_;
    std::vector<Real> P_, inv_, mt_, diffusion_, wall_volume_;
    std::vector<Real> wall_mixture_;  ///< S_w: the initial water lattice's kernel sum at each wall particle
    WallState<Dim, Real> wall_state_; ///< ghost velocities and V_w of the water's walls
    PairQuotients<Real> wall_q_;
    std::vector<Real> soil_p_;
    PairwiseDragScratch<Real> drag_scratch_;
    std::array<std::vector<Real>, Dim> soil_grad_p_;
    std::vector<Real> phi_by_id_; ///< filtered phi_l of every water particle, by id (water ids are 0..n-1)
    double phi_time_ = 0.0;
    double time_ = 0.0;
    long steps_ = 0;
    Real last_dt_ = 0;
    int last_substeps_ = 1;
    Real drag_time_ = 0; ///< s, the drag's relaxation time at the column's initial packing
};

} // namespace granval::sph
