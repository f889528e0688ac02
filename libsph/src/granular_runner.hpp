#pragma once
// The runner of a granular case, dry or submerged. Private to libsph/src.
#include "run_loop.hpp"

namespace granval::sph::run_detail {

/// The run loop of a granular case, dry (SoilSolver) or submerged (TwoFluidSolver): relaxation behind the
/// gate, release at t = 0, outputs at fixed simulated-time intervals (profiles of the soil surface,
/// diagnostics, snapshots with the stress fields; submerged: the pore water's fields, pore-pressure
/// statistics and probes), run.json with the collapse duration; checkpoints and --resume like water runs.
template <int Dim, class Real, class Kernel, class Solver>
class SoilRunner {
    static constexpr bool kTwoFluid = requires(const Solver& s) { s.water(); };

public:
    SoilRunner(const config::Config& cfg, const CaseSpec& spec, const RunOptions& opt)
        : cfg_(cfg), spec_(spec), opt_(opt), solver_(solver_inputs(spec)), profiles_(spec) {
        diagnostics_.columns = {"step",      "t",       "dt",         "kinetic_energy",
                                "max_speed", "front_x", "max_height", "profile_change"};
        if constexpr (kTwoFluid) {
            for (const char* c :
                 {"excess_pore_pressure_min", "excess_pore_pressure_max", "excess_pore_pressure_mean",
                  "water_fraction_mean", "water_kinetic_energy", "soil_packing_median"})
                diagnostics_.columns.emplace_back(c);
            probes_.columns = {"t"};
            for (std::size_t k = 0; k + 1 < spec.probes.size(); k += 2)
                probes_.columns.push_back("excess_pore_pressure_" + std::to_string(k / 2));
        }
        diagnostics_.columns.emplace_back("wall_time");
    }

    RunSummary run() {
        RunClock clock;
        if (opt_.resume) {
            CheckpointData<Dim, Real> ck = read_checkpoint<Dim, Real>(opt_.out_dir / "checkpoint.h5", cfg_);
            solver_.restore(ck);
            restore_bookkeeping(ck, clock, diagnostics_, probes_, profiles_);
            log("resuming at step " + std::to_string(solver_.steps()) +
                ", t = " + config::format_real(solver_.time()) + " s");
        } else {
            solver_.initialise();
            if (spec_.relaxation > 0.0) {
                log("relaxing behind the gate for " + config::format_real(spec_.relaxation) +
                    " s before the release");
                solver_.relax(spec_.relaxation);
            }
            solver_.release();
        }
        if (spec_.write_particles) writer_.emplace(opt_.out_dir, clock.outputs);
        return time_loop(*this, solver_, spec_, opt_, clock);
    }

private:
    void log(const std::string& s) const {
        if (!opt_.quiet) std::cerr << "granval: " << s << "\n";
    }

    SnapshotSet soil_snapshot() const {
        const auto& s = solver_.soil();
        const auto& st = solver_.state();
        SnapshotSet out = snapshot_base(s, true);
        const std::size_t n = s.size();
        std::vector<double> sqrt_j2(n), sxx(n), syy(n), sxy(n);
        for (std::size_t i = 0; i < n; ++i) {
            sqrt_j2[i] = std::sqrt(static_cast<double>(second_deviatoric_invariant(st.stress[i])));
            sxx[i] = static_cast<double>(st.stress[i].xx);
            syy[i] = static_cast<double>(st.stress[i].yy);
            sxy[i] = static_cast<double>(st.stress[i].xy);
        }
        out.scalars["mean_pressure"] = snapshot_scalars(s.p);
        out.scalars["sqrt_j2"] = std::move(sqrt_j2);
        out.scalars["plastic_strain"] = snapshot_scalars(st.plastic_strain);
        out.scalars["solid_fraction"] = snapshot_scalars(st.solid_fraction);
        out.scalars["stress_xx"] = std::move(sxx);
        out.scalars["stress_yy"] = std::move(syy);
        out.scalars["stress_xy"] = std::move(sxy);
        if constexpr (kTwoFluid) {
            out.scalars["pore_pressure"] = snapshot_scalars(solver_.soil_pore_pressure());
            out.vectors["pore_pressure_gradient"] =
                snapshot_vectors<Dim, Real>(solver_.soil_pore_pressure_gradient(), n);
            out.vectors["acceleration"] = snapshot_vectors<Dim, Real>(s.a, n);
        }
        return out;
    }

    SnapshotSet wall_snapshot() const { return snapshot_base(solver_.wall(), false); }

public: // the time loop's callbacks
    void output(double wall) {
        const auto& f = solver_.soil();
        const auto [ke, vmax] = kinetic_energy_and_max_speed(f);
        const SurfaceProfile prof = profiles_.record(spec_, f, solver_.time());
        const double hmax = prof.h.empty() ? 0.0 : *std::max_element(prof.h.begin(), prof.h.end());
        std::vector<double> row{static_cast<double>(solver_.steps()),
                                solver_.time(),
                                static_cast<double>(solver_.last_dt()),
                                ke,
                                vmax,
                                prof.front,
                                hmax,
                                std::nan("")};
        if constexpr (kTwoFluid) {
            const PorePressureSummary pp = solver_.pore_pressure_summary();
            row.insert(row.end(), {pp.excess_min, pp.excess_max, pp.excess_mean, pp.fluid_fraction_mean,
                                   kinetic_energy_and_max_speed(solver_.water()).first, pp.packing_median});
            if (!spec_.probes.empty()) {
                std::vector<double> prow{solver_.time()};
                for (std::size_t k = 0; k + 1 < spec_.probes.size(); k += 2)
                    prow.push_back(solver_.excess_pressure_at(spec_.probes[k], spec_.probes[k + 1]));
                probes_.rows.push_back(std::move(prow));
            }
        }
        row.push_back(wall);
        diagnostics_.rows.push_back(std::move(row));
        if (writer_) {
            if constexpr (kTwoFluid)
                writer_->write(solver_.time(), {soil_snapshot(), wall_snapshot(), water_snapshot()});
            else
                writer_->write(solver_.time(), {soil_snapshot(), wall_snapshot()});
        }
    }

    /// The pore water: velocity, apparent density, pressure, excess pore pressure, water fraction phi_l.
    SnapshotSet water_snapshot() const requires kTwoFluid {
        const auto& w = solver_.water();
        SnapshotSet out = snapshot_base(w, true);
        std::vector<double> excess(w.size());
        for (std::size_t i = 0; i < w.size(); ++i)
            excess[i] = static_cast<double>(solver_.excess_pressure(i));
        out.scalars["pressure"] = snapshot_scalars(w.p);
        out.scalars["excess_pore_pressure"] = std::move(excess);
        out.scalars["water_fraction"] = snapshot_scalars(solver_.fluid_fraction());
        return out;
    }

    ProfileSeries profiles() const {
        return profiles_.series(spec_, opt_, "soil", spec_.soil.column_height, spec_.soil.column_length);
    }

    /// Particles that step: the soil, and the water of a submerged case.
    std::size_t particles() const {
        if constexpr (kTwoFluid)
            return solver_.soil().size() + solver_.water().size();
        else
            return solver_.soil().size();
    }

    void write_checkpoint_now(std::size_t outputs, double next_output, double wall) {
        CheckpointData<Dim, Real> ck;
        solver_.save(ck);
        record_bookkeeping(ck, solver_, outputs, next_output, wall, diagnostics_, probes_, profiles_);
        write_checkpoint(opt_.out_dir / "checkpoint.h5", ck, cfg_);
    }

    RunSummary finish(const std::string& status, const std::string& message, double wall, long steps_at_start,
                      double wall_before) {
        if (writer_) writer_->finish();
        RunSummary sum;
        sum.status = status;
        sum.steps = solver_.steps();
        sum.time = solver_.time();
        sum.wall_time = wall;
        sum.particles = particles();
        sum.particle_steps_per_second =
            particle_steps_rate(solver_.steps() - steps_at_start, sum.particles, wall - wall_before);
        double duration = std::nan("");
        CollapseDurationOptions copt;
        std::optional<ProfileSeries> ps_final;
        if (profiles_.t.size() >= 2) {
            ps_final = profiles();
            write_profile_series(opt_.out_dir / "profiles.h5", *ps_final);
            const CollapseDuration cd = collapse_duration(*ps_final, copt);
            duration = cd.duration;
            // The running change measure of the duration into diagnostics (NaN where t + interval is past the
            // end).
            for (auto& row : diagnostics_.rows)
                for (std::size_t k = 0; k < cd.t.size(); ++k)
                    if (std::abs(cd.t[k] - row[1]) < 1e-9) row[7] = cd.change[k];
        }
        diagnostics_.write_csv(opt_.out_dir / "diagnostics.csv");
        if (!probes_.rows.empty()) probes_.write_csv(opt_.out_dir / "probes.csv");
        const double front = profiles_.front.empty() ? std::nan("") : profiles_.front.back();
        const double hfinal = diagnostics_.rows.empty() ? std::nan("") : diagnostics_.rows.back()[6];
        const double L0 = spec_.soil.column_length;
        Json js = Json::object();
        js["status"] = status;
        js["message"] = message;
        js["case"] = spec_.name;
        js["phase"] = "soil";
        js["submerged"] = kTwoFluid;
        js["steps"] = sum.steps;
        js["time"] = sum.time;
        js["end_time"] = spec_.end_time;
        js["wall_time"] = wall;
        js["soil_particles"] = solver_.soil().size();
        js["wall_particles"] = solver_.wall().size();
        if constexpr (kTwoFluid) {
            js["water_particles"] = solver_.water().size();
            js["hydraulic_conductivity"] = spec_.pore.hydraulic_conductivity;
            js["hydraulic_conductivity_from"] = spec_.pore.kozeny_carman ? "kozeny_carman" : "case";
            js["sound_speed"] = spec_.sound_speed;
            js["soil_substeps"] = spec_.soil_substeps;
            js["soil_steps"] = solver_.soil_solver().steps();
        }
        js["threads"] = omp_get_max_threads();
        js["particle_steps_per_second"] = sum.particle_steps_per_second;
        js["collapse_duration"] = duration;
        js["collapse_threshold"] = copt.threshold;
        js["collapse_interval"] = copt.interval;
        js["collapse_min_quiet"] = copt.min_quiet;
        js["aspect_ratio"] = spec_.soil.column_height / L0;
        js["final_front"] = front;
        js["runout"] = (front - spec_.gate_x) / L0;
        js["final_height"] = hfinal / L0;
        if (spec_.front_thickness > 0.0 && ps_final) {
            // The final deposit's edge where it thins to that thickness, gaps of at most 2 dx as the contract's
            // front.
            const double edge =
                front_at_thickness(*ps_final, ps_final->nt() - 1, spec_.front_thickness, 2.0 * spec_.dx);
            js["front_thickness"] = spec_.front_thickness;
            js["runout_at_thickness"] = (edge - spec_.gate_x) / L0;
        }
        js["precision"] = name(spec_.precision);
        js["kernel"] = Kernel::name;
        js["version"] = GRANVAL_VERSION;
        write_text_atomic(opt_.out_dir / "run.json", js.dump(2) + "\n");
        return sum;
    }

    const config::Config& cfg_;
    CaseSpec spec_;
    RunOptions opt_;
    Solver solver_;
    ProfileRecorder<Dim, Real> profiles_;
    std::optional<SnapshotWriter> writer_;
    TimeSeriesTable diagnostics_, probes_;
};

} // namespace granval::sph::run_detail
