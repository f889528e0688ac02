#pragma once
// The runner of a water case (WaterSolver): outputs, probes, checkpoints, run.json. Private to libsph/src.
#include "run_loop.hpp"

namespace granval::sph::run_detail {

template <int Dim, class Real, class Kernel>
class Runner {
public:
    Runner(const config::Config& cfg, const CaseSpec& spec, const RunOptions& opt)
        : cfg_(cfg), spec_(spec), opt_(opt), solver_(solver_inputs(spec)), profiles_(spec) {
        diagnostics_.columns = {"step", "t", "dt", "kinetic_energy", "max_speed", "front_x", "wall_time"};
        probes_.columns = {"t"};
        for (std::size_t k = 0; k + 1 < spec.probes.size(); k += 2)
            probes_.columns.push_back("pressure_" + std::to_string(k / 2));
    }

    RunSummary run() {
        RunClock clock;
        if (opt_.resume) {
            CheckpointData<Dim, Real> ck = read_checkpoint<Dim, Real>(opt_.out_dir / "checkpoint.h5", cfg_);
            solver_.fluid() = std::move(ck.fluid);
            solver_.prepare_restart();
            solver_.set_time(ck.time, ck.steps);
            restore_bookkeeping(ck, clock, diagnostics_, probes_, profiles_);
            log("resuming at step " + std::to_string(ck.steps) + ", t = " + config::format_real(ck.time) +
                " s");
        } else {
            solver_.initialise();
            if (spec_.relaxation > 0.0) {
                log("relaxing for " + config::format_real(spec_.relaxation) + " s before the release");
                solver_.relax(spec_.relaxation);
            }
        }
        if (spec_.write_particles) writer_.emplace(opt_.out_dir, clock.outputs);
        return time_loop(*this, solver_, spec_, opt_, clock);
    }

    std::size_t particles() const { return solver_.fluid().size(); }

private:
    void log(const std::string& s) const {
        if (!opt_.quiet) std::cerr << "granval: " << s << "\n";
    }

    /// Fields of one set for a snapshot; moving sets carry velocity and acceleration, fixed walls only their
    /// pressure and density (what the fluid feels).
    SnapshotSet snapshot_of(const ParticleSet<Dim, Real>& s, bool moving) const {
        SnapshotSet out = snapshot_base(s, moving);
        if (moving) out.vectors["acceleration"] = snapshot_vectors<Dim, Real>(s.a, s.size());
        out.scalars["pressure"] = snapshot_scalars(s.p);
        return out;
    }

public: // the time loop's callbacks
    void output(double wall) {
        const auto& f = solver_.fluid();
        const auto [ke, vmax] = kinetic_energy_and_max_speed(f);
        const SurfaceProfile prof = profiles_.record(spec_, f, solver_.time());
        diagnostics_.rows.push_back({static_cast<double>(solver_.steps()), solver_.time(),
                                     static_cast<double>(solver_.last_dt()), ke, vmax, prof.front, wall});
        if (!spec_.probes.empty()) {
            std::vector<double> row{solver_.time()};
            for (std::size_t k = 0; k + 1 < spec_.probes.size(); k += 2)
                row.push_back(probe_pressure(spec_.probes[k], spec_.probes[k + 1]));
            probes_.rows.push_back(std::move(row));
        }
        if (writer_)
            writer_->write(solver_.time(), {snapshot_of(f, true), snapshot_of(solver_.wall(), false)});
    }

    /// Shepard-interpolated fluid pressure at a point (0 where no fluid is within the support).
    double probe_pressure(double px, double py) const {
        const auto& f = solver_.fluid();
        const auto& k = solver_.kernel();
        const Vec<Dim, Real> p{{static_cast<Real>(px), static_cast<Real>(py)}};
        double sw = 0.0, spw = 0.0;
        solver_.fluid_cells().for_each_range(p, [&](std::size_t b, std::size_t e) {
            for (std::size_t j = b; j < e; ++j) {
                const double dx = px - static_cast<double>(f.x[0][j]),
                             dy = py - static_cast<double>(f.x[1][j]);
                const double w = static_cast<double>(k.W(static_cast<Real>(std::sqrt(dx * dx + dy * dy))));
                sw += w;
                spw += w * static_cast<double>(f.p[j]);
            }
        });
        return sw > 0.0 ? spw / sw : 0.0;
    }

    void write_checkpoint_now(std::size_t outputs, double next_output, double wall) {
        CheckpointData<Dim, Real> ck;
        ck.fluid = solver_.fluid();
        record_bookkeeping(ck, solver_, outputs, next_output, wall, diagnostics_, probes_, profiles_);
        write_checkpoint(opt_.out_dir / "checkpoint.h5", ck, cfg_);
    }

    ProfileSeries profiles() const {
        const Block& top = spec_.water.back();
        return profiles_.series(spec_, opt_, "water", top.y1, top.x1 - top.x0);
    }

    RunSummary finish(const std::string& status, const std::string& message, double wall, long steps_at_start,
                      double wall_before) {
        if (writer_) writer_->finish();
        diagnostics_.write_csv(opt_.out_dir / "diagnostics.csv");
        if (!probes_.rows.empty()) probes_.write_csv(opt_.out_dir / "probes.csv");
        RunSummary sum;
        sum.status = status;
        sum.steps = solver_.steps();
        sum.time = solver_.time();
        sum.wall_time = wall;
        sum.particles = solver_.fluid().size();
        sum.particle_steps_per_second =
            particle_steps_rate(solver_.steps() - steps_at_start, sum.particles, wall - wall_before);
        double duration = std::nan("");
        if (profiles_.t.size() >= 2) {
            const ProfileSeries ps = profiles();
            write_profile_series(opt_.out_dir / "profiles.h5", ps);
            duration = collapse_duration(ps).duration;
        }
        Json js = Json::object();
        js["status"] = status;
        js["message"] = message;
        js["case"] = spec_.name;
        js["steps"] = sum.steps;
        js["time"] = sum.time;
        js["end_time"] = spec_.end_time;
        js["wall_time"] = wall;
        js["fluid_particles"] = sum.particles;
        js["wall_particles"] = solver_.wall().size();
        js["threads"] = omp_get_max_threads();
        js["particle_steps_per_second"] = sum.particle_steps_per_second;
        js["collapse_duration"] = duration;
        js["precision"] = name(spec_.precision);
        js["kernel"] = Kernel::name;
        js["version"] = GRANVAL_VERSION;
        write_text_atomic(opt_.out_dir / "run.json", js.dump(2) + "\n");
        return sum;
    }

    const config::Config& cfg_;
    CaseSpec spec_;
    RunOptions opt_;
    WaterSolver<Dim, Real, Kernel> solver_;
    ProfileRecorder<Dim, Real> profiles_;
    std::optional<SnapshotWriter> writer_;
    TimeSeriesTable diagnostics_, probes_;
};

} // namespace granval::sph::run_detail
