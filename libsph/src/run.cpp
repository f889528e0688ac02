// The run loop around a solver: outputs at fixed simulated-time intervals, progress, checkpoints,
// interruption and resume, and the final files of the run folder (docs/formats.md).
#include "granval/core/atomic_file.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/error.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/sph/checkpoint.hpp"
#include "granval/sph/kernels.hpp"
#include "granval/sph/output.hpp"
#include "granval/sph/progress.hpp"
#include "granval/sph/simulate.hpp"
#include "granval/sph/soil_solver.hpp"
#include "granval/sph/surface_profile.hpp"
#include "granval/sph/two_fluid_solver.hpp"
#include "granval/sph/water_solver.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <omp.h>
#include <optional>
#include <sstream>

namespace granval::sph {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
    g_signal.store(sig);
}

/// Installs SIGINT/SIGTERM handlers for the lifetime of the run, restores the previous ones after.
class SignalGuard {
public:
    SignalGuard() {
        g_signal.store(0);
        old_int_ = std::signal(SIGINT, on_signal);
        old_term_ = std::signal(SIGTERM, on_signal);
    }
    ~SignalGuard() {
        std::signal(SIGINT, old_int_);
        std::signal(SIGTERM, old_term_);
    }
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;

private:
    void (*old_int_)(int);
    void (*old_term_)(int);
};

std::string json_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        if (c == '\n') {
            o += "\\n";
            continue;
        }
        o += c;
    }
    return o;
}

/// The profile series of a run, one surface profile per output, shared by both runners: the camera's view of
/// the phase that makes the surface (water, or soil), on the x grid of the case (docs/formats.md).
template <int Dim, class Real>
struct ProfileRecorder {
    std::vector<double> x; ///< m, bin centres
    std::vector<double> t, front;
    std::vector<std::vector<double>> h;

    explicit ProfileRecorder(const CaseSpec& spec) : x(profile_grid(spec.tank_length, spec.profile_dx)) {}

    SurfaceProfile record(const CaseSpec& spec, const ParticleSet<Dim, Real>& set, double time) {
        SurfaceProfile p =
            surface_profile(set, spec.profile_dx, x.size(), spec.dx, spec.gate_x, +1, 2.0 * spec.dx);
        t.push_back(time);
        h.push_back(p.h);
        front.push_back(p.front);
        return p;
    }

    [[nodiscard]] ProfileSeries series(const CaseSpec& spec, const RunOptions& opt, const std::string& phase,
                                       double column_height, double column_length) const {
        ProfileSeries s;
        s.x = x;
        s.t = t;
        for (const auto& row : h)
            s.h.insert(s.h.end(), row.begin(), row.end());
        s.front = front;
        s.source = "simulation";
        s.gate_x = spec.gate_x;
        s.flow_direction = +1;
        s.t0 = 0.0;
        s.column_height = column_height;
        s.column_length = column_length;
        s.provenance["case"] = spec.name;
        s.provenance["case_file"] = opt.case_file;
        s.provenance["phase"] = phase;
        s.provenance["dx"] = config::format_real(spec.dx);
        s.provenance["version"] = GRANVAL_VERSION;
        s.provenance["definition"] =
            "h = top of the highest " + phase + " particle (y + dx/2) per bin; docs/formats.md";
        return s;
    }
};

/// The run loop's part of a checkpoint, shared by both runners: clock, output bookkeeping, time series.
template <class Checkpoint, class Solver, class Recorder>
void record_bookkeeping(Checkpoint& ck, const Solver& solver, std::size_t outputs, double next_output,
                        double wall, const TimeSeriesTable& diagnostics, const TimeSeriesTable& probes,
                        const Recorder& profiles) {
    ck.time = solver.time();
    ck.steps = solver.steps();
    ck.outputs = outputs;
    ck.next_output = next_output;
    ck.wall_time = wall;
    ck.diagnostics = diagnostics.rows;
    ck.probes = probes.rows;
    ck.profile_t = profiles.t;
    ck.profile_h = profiles.h;
    ck.profile_front = profiles.front;
}

/// The inverse of record_bookkeeping, on resume.
template <class Checkpoint, class Recorder>
void restore_bookkeeping(Checkpoint& ck, std::size_t& outputs, double& next_output, double& wall,
                         TimeSeriesTable& diagnostics, TimeSeriesTable& probes, Recorder& profiles) {
    diagnostics.rows = std::move(ck.diagnostics);
    probes.rows = std::move(ck.probes);
    profiles.t = std::move(ck.profile_t);
    profiles.h = std::move(ck.profile_h);
    profiles.front = std::move(ck.profile_front);
    outputs = ck.outputs;
    next_output = ck.next_output;
    wall = ck.wall_time;
}

/// Particle-steps per second of one session of a run.
inline double particle_steps_rate(long steps, std::size_t particles, double session_wall) {
    return session_wall > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / session_wall
                            : 0.0;
}

/// The time loop both runners share: outputs at fixed simulated-time intervals, checkpoints on Ctrl-C and
/// every output.checkpoint_interval of wall time, the non-finite check every 20 steps, and a failure that
/// keeps what was written. `owner` provides output(wall), write_checkpoint_now(outputs, next_output, wall),
/// finish(status, message, wall, steps_at_start, wall_before) and particles().
template <class Owner, class Solver>
RunSummary time_loop(Owner& owner, Solver& solver, const CaseSpec& spec, const RunOptions& opt,
                     std::size_t outputs_done, double next_output, double wall_before,
                     std::chrono::steady_clock::time_point start) {
    using Real = std::decay_t<decltype(solver.last_dt())>;
    Progress progress(opt.quiet, spec.end_time);
    auto wall_now = [&] {
        return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    double last_checkpoint = wall_now();
    const long steps_at_start = solver.steps();
    const double eps = 1e-9 * spec.output_interval;
    std::string failure;
    try {
        for (;;) {
            if (solver.time() >= next_output - eps) {
                owner.output(wall_now());
                ++outputs_done;
                next_output = static_cast<double>(outputs_done) * spec.output_interval;
            }
            if (solver.time() >= spec.end_time - eps) break;
            if (const int sig = g_signal.load()) {
                owner.write_checkpoint_now(outputs_done, next_output, wall_now());
                owner.finish("interrupted", "signal " + std::to_string(sig), wall_now(), steps_at_start,
                             wall_before);
                throw Interrupted("interrupted by signal " + std::to_string(sig) + " at step " +
                                  std::to_string(solver.steps()) +
                                  ", t = " + config::format_real(solver.time()) +
                                  " s; checkpoint written, continue with --resume");
            }
            const double target = std::min(next_output, spec.end_time);
            solver.step(static_cast<Real>(std::max(target - solver.time(), 1e-30)));
            if (solver.steps() % 20 == 0) {
                if (std::string bad = solver.find_non_finite(); !bad.empty())
                    throw Error("non-finite " + bad);
            }
            progress.update(solver.steps(), solver.time(), static_cast<double>(solver.last_dt()),
                            owner.particles());
            if (wall_now() - last_checkpoint > spec.checkpoint_interval) {
                owner.write_checkpoint_now(outputs_done, next_output, wall_now());
                last_checkpoint = wall_now();
            }
        }
    } catch (const Interrupted&) {
        throw;
    } catch (const Error& e) {
        std::string detail = e.what();
        if (std::string bad = solver.find_non_finite(); !bad.empty()) detail = "non-finite " + bad;
        failure = "the run stopped at step " + std::to_string(solver.steps()) +
                  ", t = " + config::format_real(solver.time()) + " s: " + detail +
                  " (outputs up to then are kept; a run that went unstable needs a smaller sph.cfl or dx)";
    }
    progress.done();
    if (!failure.empty()) {
        owner.finish("failed", failure, wall_now(), steps_at_start, wall_before);
        throw Error(failure);
    }
    fs::remove(opt.out_dir / "checkpoint.h5");
    return owner.finish("complete", "", wall_now(), steps_at_start, wall_before);
}

template <int Dim, class Real, class Kernel>
class Runner {
public:
    Runner(const config::Config& cfg, const CaseSpec& spec, const RunOptions& opt)
        : cfg_(cfg), spec_(spec), opt_(opt), solver_(spec), profiles_(spec) {
        diagnostics_.columns = {"step", "t", "dt", "kinetic_energy", "max_speed", "front_x", "wall_time"};
        probes_.columns = {"t"};
        for (std::size_t k = 0; k + 1 < spec.probes.size(); k += 2)
            probes_.columns.push_back("pressure_" + std::to_string(k / 2));
    }

    RunSummary run() {
        const auto start = std::chrono::steady_clock::now();
        double wall_before = 0.0; // wall time of earlier sessions (resume)
        std::size_t outputs_done = 0;
        double next_output = 0.0;
        if (opt_.resume) {
            CheckpointData<Dim, Real> ck = read_checkpoint<Dim, Real>(opt_.out_dir / "checkpoint.h5", cfg_);
            solver_.fluid() = std::move(ck.fluid);
            solver_.prepare_restart();
            solver_.set_time(ck.time, ck.steps);
            restore_bookkeeping(ck, outputs_done, next_output, wall_before, diagnostics_, probes_, profiles_);
            log("resuming at step " + std::to_string(ck.steps) + ", t = " + config::format_real(ck.time) +
                " s");
        } else {
            solver_.initialise();
            if (spec_.relaxation > 0.0) {
                log("relaxing for " + config::format_real(spec_.relaxation) + " s before the release");
                solver_.relax(spec_.relaxation);
            }
        }
        if (spec_.write_particles) writer_.emplace(opt_.out_dir, outputs_done);
        return time_loop(*this, solver_, spec_, opt_, outputs_done, next_output, wall_before, start);
    }

    std::size_t particles() const { return solver_.fluid().size(); }

private:
    void log(const std::string& s) const {
        if (!opt_.quiet) std::cerr << "granval: " << s << "\n";
    }

    /// Fields of one set for a snapshot; moving sets carry velocity and acceleration, fixed walls only their
    /// pressure and density (what the fluid feels).
    SnapshotSet snapshot_of(const ParticleSet<Dim, Real>& s, bool moving) const {
        SnapshotSet out;
        out.name = s.name;
        const std::size_t n = s.size();
        out.position.assign(3 * n, 0.0);
        std::vector<double> vel(3 * n, 0.0), acc(3 * n, 0.0);
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < Dim; ++d) {
                out.position[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(s.x[d][i]);
                vel[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(s.v[d][i]);
                acc[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(s.a[d][i]);
            }
        if (moving) {
            out.vectors["velocity"] = std::move(vel);
            out.vectors["acceleration"] = std::move(acc);
            out.scalars["id"] = std::vector<double>(s.id.begin(), s.id.end());
        }
        out.scalars["density"] = std::vector<double>(s.rho.begin(), s.rho.end());
        out.scalars["pressure"] = std::vector<double>(s.p.begin(), s.p.end());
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
        std::ostringstream js;
        js << "{\n  \"status\": \"" << status << "\",\n  \"message\": \"" << json_escape(message) << "\",\n"
           << "  \"case\": \"" << json_escape(spec_.name) << "\",\n  \"steps\": " << sum.steps << ",\n"
           << "  \"time\": " << config::format_real(sum.time)
           << ",\n  \"end_time\": " << config::format_real(spec_.end_time)
           << ",\n  \"wall_time\": " << config::format_real(wall)
           << ",\n  \"fluid_particles\": " << sum.particles
           << ",\n  \"wall_particles\": " << solver_.wall().size()
           << ",\n  \"threads\": " << omp_get_max_threads()
           << ",\n  \"particle_steps_per_second\": " << config::format_real(sum.particle_steps_per_second)
           << ",\n  \"collapse_duration\": "
           << (std::isfinite(duration) ? config::format_real(duration) : "null") << ",\n  \"precision\": \""
           << spec_.precision << "\",\n  \"kernel\": \"" << Kernel::name << "\",\n  \"version\": \""
           << GRANVAL_VERSION << "\"\n}\n";
        write_text_atomic(opt_.out_dir / "run.json", js.str());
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

/// The run loop of a granular case, dry (SoilSolver) or submerged (TwoFluidSolver): relaxation behind the
/// gate, release at t = 0, outputs at fixed simulated-time intervals (profiles of the soil surface,
/// diagnostics, snapshots with the stress fields; submerged: the pore water's fields, pore-pressure
/// statistics and probes), run.json with the collapse duration. No checkpoints yet: an interruption ends the
/// run with everything written so far (status "interrupted"), and --resume is refused for soil cases.
template <int Dim, class Real, class Kernel, class Solver>
class SoilRunner {
    static constexpr bool kTwoFluid = requires(const Solver& s) { s.water(); };

public:
    SoilRunner(const config::Config& cfg, const CaseSpec& spec, const RunOptions& opt)
        : cfg_(cfg), spec_(spec), opt_(opt), solver_(spec), profiles_(spec) {
        diagnostics_.columns = {"step",      "t",       "dt",         "kinetic_energy",
                                "max_speed", "front_x", "max_height", "profile_change"};
        if constexpr (kTwoFluid) {
            for (const char* c : {"excess_pore_pressure_min", "excess_pore_pressure_max",
                                  "excess_pore_pressure_mean", "water_fraction_mean", "water_kinetic_energy"})
                diagnostics_.columns.emplace_back(c);
            probes_.columns = {"t"};
            for (std::size_t k = 0; k + 1 < spec.probes.size(); k += 2)
                probes_.columns.push_back("excess_pore_pressure_" + std::to_string(k / 2));
        }
        diagnostics_.columns.emplace_back("wall_time");
    }

    RunSummary run() {
        const auto start = std::chrono::steady_clock::now();
        double wall_before = 0.0; // wall time of earlier sessions (resume)
        std::size_t outputs_done = 0;
        double next_output = 0.0;
        if (opt_.resume) {
            CheckpointData<Dim, Real> ck = read_checkpoint<Dim, Real>(opt_.out_dir / "checkpoint.h5", cfg_);
            solver_.restore(ck);
            restore_bookkeeping(ck, outputs_done, next_output, wall_before, diagnostics_, probes_, profiles_);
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
        if (spec_.write_particles) writer_.emplace(opt_.out_dir, outputs_done);
        return time_loop(*this, solver_, spec_, opt_, outputs_done, next_output, wall_before, start);
    }

private:
    void log(const std::string& s) const {
        if (!opt_.quiet) std::cerr << "granval: " << s << "\n";
    }

    SnapshotSet soil_snapshot() const {
        const auto& s = solver_.soil();
        const auto& st = solver_.state();
        SnapshotSet out;
        out.name = s.name;
        const std::size_t n = s.size();
        out.position.assign(3 * n, 0.0);
        std::vector<double> vel(3 * n, 0.0), sqrt_j2(n), ep(n), sxx(n), syy(n), sxy(n);
        for (std::size_t i = 0; i < n; ++i) {
            for (int d = 0; d < Dim; ++d) {
                out.position[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(s.x[d][i]);
                vel[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(s.v[d][i]);
            }
            sqrt_j2[i] = std::sqrt(static_cast<double>(second_deviatoric_invariant(st.stress[i])));
            ep[i] = static_cast<double>(st.plastic_strain[i]);
            sxx[i] = static_cast<double>(st.stress[i].xx);
            syy[i] = static_cast<double>(st.stress[i].yy);
            sxy[i] = static_cast<double>(st.stress[i].xy);
        }
        out.vectors["velocity"] = std::move(vel);
        out.scalars["id"] = std::vector<double>(s.id.begin(), s.id.end());
        out.scalars["density"] = std::vector<double>(s.rho.begin(), s.rho.end());
        out.scalars["mean_pressure"] = std::vector<double>(s.p.begin(), s.p.end());
        out.scalars["sqrt_j2"] = std::move(sqrt_j2);
        out.scalars["plastic_strain"] = std::move(ep);
        out.scalars["solid_fraction"] =
            std::vector<double>(st.solid_fraction.begin(), st.solid_fraction.end());
        out.scalars["stress_xx"] = std::move(sxx);
        out.scalars["stress_yy"] = std::move(syy);
        out.scalars["stress_xy"] = std::move(sxy);
        if constexpr (kTwoFluid) {
            const auto& pp = solver_.soil_pore_pressure();
            out.scalars["pore_pressure"] = std::vector<double>(pp.begin(), pp.end());
            const auto& gp = solver_.soil_pore_pressure_gradient();
            std::vector<double> grad(3 * n, 0.0), acc(3 * n, 0.0);
            for (std::size_t i = 0; i < n; ++i)
                for (int d = 0; d < Dim; ++d) {
                    grad[3 * i + static_cast<std::size_t>(d)] =
                        static_cast<double>(gp[static_cast<std::size_t>(d)][i]);
                    acc[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(s.a[d][i]);
                }
            out.vectors["pore_pressure_gradient"] = std::move(grad);
            out.vectors["acceleration"] = std::move(acc);
        }
        return out;
    }

    SnapshotSet wall_snapshot() const {
        const auto& w = solver_.wall();
        SnapshotSet out;
        out.name = w.name;
        out.position.assign(3 * w.size(), 0.0);
        for (std::size_t i = 0; i < w.size(); ++i)
            for (int d = 0; d < Dim; ++d)
                out.position[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(w.x[d][i]);
        out.scalars["density"] = std::vector<double>(w.rho.begin(), w.rho.end());
        return out;
    }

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
                                   kinetic_energy_and_max_speed(solver_.water()).first});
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
        SnapshotSet out;
        out.name = w.name;
        const std::size_t n = w.size();
        out.position.assign(3 * n, 0.0);
        std::vector<double> vel(3 * n, 0.0), excess(n);
        for (std::size_t i = 0; i < n; ++i) {
            for (int d = 0; d < Dim; ++d) {
                out.position[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(w.x[d][i]);
                vel[3 * i + static_cast<std::size_t>(d)] = static_cast<double>(w.v[d][i]);
            }
            excess[i] = static_cast<double>(solver_.excess_pressure(i));
        }
        out.vectors["velocity"] = std::move(vel);
        out.scalars["id"] = std::vector<double>(w.id.begin(), w.id.end());
        out.scalars["density"] = std::vector<double>(w.rho.begin(), w.rho.end());
        out.scalars["pressure"] = std::vector<double>(w.p.begin(), w.p.end());
        out.scalars["excess_pore_pressure"] = std::move(excess);
        const auto& phi = solver_.fluid_fraction();
        out.scalars["water_fraction"] = std::vector<double>(phi.begin(), phi.end());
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
        if (profiles_.t.size() >= 2) {
            const ProfileSeries ps = profiles();
            write_profile_series(opt_.out_dir / "profiles.h5", ps);
            const CollapseDuration cd = collapse_duration(ps, copt);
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
        auto num = [](double v) { return std::isfinite(v) ? config::format_real(v) : std::string("null"); };
        std::ostringstream js;
        js << "{\n  \"status\": \"" << status << "\",\n  \"message\": \"" << json_escape(message) << "\",\n"
           << "  \"case\": \"" << json_escape(spec_.name) << "\",\n  \"phase\": \"soil\",\n"
           << "  \"submerged\": " << (kTwoFluid ? "true" : "false") << ",\n  \"steps\": " << sum.steps
           << ",\n"
           << "  \"time\": " << config::format_real(sum.time)
           << ",\n  \"end_time\": " << config::format_real(spec_.end_time)
           << ",\n  \"wall_time\": " << config::format_real(wall)
           << ",\n  \"soil_particles\": " << sum.particles
           << ",\n  \"wall_particles\": " << solver_.wall().size() << water_json()
           << ",\n  \"threads\": " << omp_get_max_threads()
           << ",\n  \"particle_steps_per_second\": " << config::format_real(sum.particle_steps_per_second)
           << ",\n  \"collapse_duration\": " << num(duration)
           << ",\n  \"collapse_threshold\": " << config::format_real(copt.threshold)
           << ",\n  \"collapse_interval\": " << config::format_real(copt.interval)
           << ",\n  \"aspect_ratio\": " << config::format_real(spec_.soil.column_height / L0)
           << ",\n  \"final_front\": " << num(front)
           << ",\n  \"runout\": " << num((front - spec_.gate_x) / L0)
           << ",\n  \"final_height\": " << num(hfinal / L0) << ",\n  \"precision\": \"" << spec_.precision
           << "\",\n  \"kernel\": \"" << Kernel::name << "\",\n  \"version\": \"" << GRANVAL_VERSION
           << "\"\n}\n";
        write_text_atomic(opt_.out_dir / "run.json", js.str());
        return sum;
    }

    /// run.json entries of the pore water (submerged cases).
    std::string water_json() const {
        if constexpr (kTwoFluid) {
            std::ostringstream o;
            o << ",\n  \"water_particles\": " << solver_.water().size()
              << ",\n  \"hydraulic_conductivity\": " << config::format_real(spec_.pore.hydraulic_conductivity)
              << ",\n  \"hydraulic_conductivity_from\": \""
              << (spec_.pore.kozeny_carman ? "kozeny_carman" : "case")
              << "\",\n  \"sound_speed\": " << config::format_real(spec_.sound_speed);
            return o.str();
        }
        return {};
    }

    const config::Config& cfg_;
    CaseSpec spec_;
    RunOptions opt_;
    Solver solver_;
    ProfileRecorder<Dim, Real> profiles_;
    std::optional<SnapshotWriter> writer_;
    TimeSeriesTable diagnostics_, probes_;
};

template <class Real>
RunSummary run_with_precision(const config::Config& cfg, const CaseSpec& spec, const RunOptions& opt) {
    using Wendland = WendlandC2<2, Real>;
    using Cubic = CubicSpline<2, Real>;
    if (spec.submerged()) {
        if (spec.kernel == "cubic_spline")
            return SoilRunner<2, Real, Cubic, TwoFluidSolver<2, Real, Cubic>>(cfg, spec, opt).run();
        return SoilRunner<2, Real, Wendland, TwoFluidSolver<2, Real, Wendland>>(cfg, spec, opt).run();
    }
    if (spec.soil.present) {
        if (spec.kernel == "cubic_spline")
            return SoilRunner<2, Real, Cubic, SoilSolver<2, Real, Cubic>>(cfg, spec, opt).run();
        return SoilRunner<2, Real, Wendland, SoilSolver<2, Real, Wendland>>(cfg, spec, opt).run();
    }
    if (spec.kernel == "cubic_spline") return Runner<2, Real, CubicSpline<2, Real>>(cfg, spec, opt).run();
    return Runner<2, Real, WendlandC2<2, Real>>(cfg, spec, opt).run();
}

} // namespace

RunSummary run_simulation(const config::Config& cfg, const RunOptions& opt) {
    SignalGuard signals; // from the start, so an early Ctrl-C still ends with a checkpoint at the first step
    const CaseSpec spec = resolve_case(cfg);
    ensure_writable_directory(opt.out_dir);
    if (opt.resume && !fs::exists(opt.out_dir / "checkpoint.h5"))
        throw Error("--resume: no checkpoint in '" + opt.out_dir.string() +
                    "' (checkpoint.h5 is written on interruption "
                    "and every output.checkpoint_interval seconds)");
    if (!opt.resume) {
        for (const char* stale : {"run.json", "profiles.h5", "diagnostics.csv", "probes.csv", "particles.h5",
                                  "particles.xdmf", "checkpoint.h5"})
            fs::remove(opt.out_dir / stale);
    }
    write_text_atomic(opt.out_dir / "case.resolved.toml", cfg.to_toml());
    if (spec.threads > 0) omp_set_num_threads(spec.threads);
    if (!opt.quiet)
        std::cerr << "granval: case '" << spec.name << "': about " << spec.estimated_particles
                  << (spec.submerged()    ? " soil and water"
                      : spec.soil.present ? " soil"
                                          : " water")
                  << " particles, dx = " << config::format_real(spec.dx) << " m, "
                  << (spec.soil.present && !spec.submerged()
                          ? std::string()
                          : "c0 = " + config::format_real(spec.sound_speed) + " m/s, ")
                  << omp_get_max_threads() << " threads, " << spec.precision << "\n";
    if (spec.precision == "float") return run_with_precision<float>(cfg, spec, opt);
    return run_with_precision<double>(cfg, spec, opt);
}

} // namespace granval::sph
