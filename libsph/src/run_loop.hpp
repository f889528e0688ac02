#pragma once
// The run loop shared by the runners of `granval simulate` (water_runner.hpp, granular_runner.hpp): signal
// handling, the profile recorder, the checkpoint bookkeeping and the time loop. Private to libsph/src,
// included by run.cpp only.
#include "granval/core/atomic_file.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/cpu_load.hpp"
#include "granval/core/error.hpp"
#include "granval/core/json.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/io/checkpoint.hpp"
#include "granval/sph/io/output.hpp"
#include "granval/sph/io/progress.hpp"
#include "granval/sph/io/simulate.hpp"
#include "granval/sph/operators/surface_profile.hpp"
#include "granval/sph/solvers/soil_solver.hpp"
#include "granval/sph/solvers/two_fluid_solver.hpp"
#include "granval/sph/solvers/water_solver.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <omp.h>
#include <optional>
#include <sstream>

namespace granval::sph::run_detail {

namespace fs = std::filesystem;

inline std::atomic<int> g_signal{0};
extern "C" inline void on_signal(int sig) {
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
            "h = bin mean of the silhouette of the " + phase + " particles' dx squares; docs/formats.md";
        return s;
    }
};

/// A per-particle vector field (Dim arrays) as the [N, 3] array of a snapshot (z = 0 in 2D).
template <int Dim, class Real>
std::vector<double> snapshot_vectors(const std::array<std::vector<Real>, Dim>& field, std::size_t n) {
    std::vector<double> out(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < Dim; ++d)
            out[3 * i + static_cast<std::size_t>(d)] =
                static_cast<double>(field[static_cast<std::size_t>(d)][i]);
    return out;
}

/// A per-particle scalar field as a snapshot array.
template <class T>
std::vector<double> snapshot_scalars(const std::vector<T>& field) {
    return std::vector<double>(field.begin(), field.end());
}

/// The part of every set's snapshot: its name, positions and density; `moving` sets add velocity and id.
template <int Dim, class Real>
SnapshotSet snapshot_base(const ParticleSet<Dim, Real>& s, bool moving) {
    SnapshotSet out;
    out.name = s.name;
    out.position = snapshot_vectors<Dim, Real>(s.x, s.size());
    out.scalars["density"] = snapshot_scalars(s.rho);
    if (moving) {
        out.vectors["velocity"] = snapshot_vectors<Dim, Real>(s.v, s.size());
        out.scalars["id"] = snapshot_scalars(s.id);
    }
    return out;
}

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

/// Where a run stands: outputs written, the next output time, the wall time of earlier sessions (resume) and
/// when this part of the run started. A fresh run starts at zero; restore_bookkeeping fills it on resume.
struct RunClock {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::size_t outputs = 0;
    double next_output = 0.0;
    double wall_before = 0.0;
};

/// The inverse of record_bookkeeping, on resume.
template <class Checkpoint, class Recorder>
void restore_bookkeeping(Checkpoint& ck, RunClock& clock, TimeSeriesTable& diagnostics,
                         TimeSeriesTable& probes, Recorder& profiles) {
    diagnostics.rows = std::move(ck.diagnostics);
    probes.rows = std::move(ck.probes);
    profiles.t = std::move(ck.profile_t);
    profiles.h = std::move(ck.profile_h);
    profiles.front = std::move(ck.profile_front);
    clock.outputs = ck.outputs;
    clock.next_output = ck.next_output;
    clock.wall_before = ck.wall_time;
}

/// Particle-steps per second of one session of a run.
inline double particle_steps_rate(long steps, std::size_t particles, double session_wall) {
    return session_wall > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / session_wall
                            : 0.0;
}

/// Ctrl-C or SIGTERM: a checkpoint, the outputs so far, and a message that says which of them were written.
/// Throws Interrupted when the checkpoint was written, granval::Error when it was not.
template <class Owner, class Solver, class WallNow>
[[noreturn]] void interrupt(Owner& owner, const Solver& solver, int sig, const fs::path& checkpoint,
                            double checkpoint_time, std::size_t outputs_done, double next_output,
                            const WallNow& wall_now, long steps_at_start, double wall_before) {
    const std::string where = "interrupted by signal " + std::to_string(sig) + " at step " +
                              std::to_string(solver.steps()) + ", t = " + config::format_real(solver.time()) +
                              " s";
    std::string checkpoint_error;
    try {
        owner.write_checkpoint_now(outputs_done, next_output, wall_now());
    } catch (const Error& e) {
        checkpoint_error = e.what();
    }
    std::string outputs_error;
    try {
        owner.finish(
            "interrupted",
            "signal " + std::to_string(sig) +
                (checkpoint_error.empty() ? std::string() : "; checkpoint not written: " + checkpoint_error),
            wall_now(), steps_at_start, wall_before);
    } catch (const Error& e) {
        outputs_error = std::string("; the outputs could not all be written: ") + e.what();
    }
    if (checkpoint_error.empty())
        throw Interrupted(where + "; checkpoint written, continue with --resume" + outputs_error);
    throw Error(where + "; the checkpoint could not be written: " + checkpoint_error +
                (std::isfinite(checkpoint_time) && fs::exists(checkpoint)
                     ? "; the previous checkpoint (t = " + config::format_real(checkpoint_time) +
                           " s) is kept, --resume continues from it"
                     : std::string("; no checkpoint exists, the run cannot be resumed")) +
                outputs_error);
}

/// The smallest step, as a fraction of the session's first step, before a run is stopped: a step that
/// shrinks a thousandfold means a particle pair or a stress went unstable, and the run would crawl for hours.
inline constexpr double kMinStepRatio = 1e-3;

/// Wall time before the first periodic checkpoint: early, so a crash in the first minutes loses little;
/// then every output.checkpoint_interval.
inline constexpr double kFirstCheckpointWall = 60.0;
/// Wall seconds between two looks at the machine's load when the thread count follows it.
inline constexpr double kThreadCheckWall = 10.0;

/// Whether the thread count follows the machine's load (cpu_load.hpp): sph.threads = 0 and no
/// OMP_NUM_THREADS in the environment.
inline bool threads_follow_load(const CaseSpec& spec) {
    return spec.threads == 0 && std::getenv("OMP_NUM_THREADS") == nullptr;
}

/// The time loop both runners share: outputs at fixed simulated-time intervals and one at the end time,
/// checkpoints on Ctrl-C and every output.checkpoint_interval of wall time (the first after a minute), the
/// non-finite and time-step checks, and a failure that keeps what was written. `owner` provides
/// output(wall), write_checkpoint_now(outputs, next_output, wall), finish(status, message, wall,
/// steps_at_start, wall_before) and particles().
template <class Owner, class Solver>
RunSummary time_loop(Owner& owner, Solver& solver, const CaseSpec& spec, const RunOptions& opt,
                     const RunClock& clock) {
    using Real = std::decay_t<decltype(solver.last_dt())>;
    std::size_t outputs_done = clock.outputs;
    double next_output = clock.next_output;
    const double wall_before = clock.wall_before;
    const auto start = clock.start;
    Progress progress(opt.quiet, spec.end_time);
    auto wall_now = [&] {
        return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    const fs::path checkpoint = opt.out_dir / "checkpoint.h5";
    double last_checkpoint = wall_now();
    double checkpoint_wait = std::min(kFirstCheckpointWall, spec.checkpoint_interval);
    // sph.threads = 0: as many threads as the cores other processes leave free, looked at again every
    // kThreadCheckWall (the pair loops' results do not depend on the thread count, neighbours.hpp).
    std::optional<CpuLoadMonitor> load;
    if (threads_follow_load(spec)) load.emplace(omp_get_num_procs());
    double last_thread_check = wall_now();
    // Simulated time of the checkpoint on disk (NaN: none); a resumed run starts from one.
    double checkpoint_time = opt.resume ? solver.time() : std::nan("");
    const long steps_at_start = solver.steps();
    const double eps = 1e-9 * spec.output_interval;
    double first_dt = 0.0;
    int caught_signal = 0;
    std::string failure;
    try {
        for (;;) {
            bool output_now = false;
            if (solver.time() >= next_output - eps) {
                owner.output(wall_now());
                ++outputs_done;
                next_output = static_cast<double>(outputs_done) * spec.output_interval;
                output_now = true;
            }
            if (solver.time() >= spec.end_time - eps) {
                // The final state, also when the end time is not a multiple of output.interval.
                if (!output_now) {
                    owner.output(wall_now());
                    ++outputs_done;
                }
                break;
            }
            if (const int sig = g_signal.load()) {
                caught_signal = sig;
                break;
            }
            const double target = std::min(next_output, spec.end_time);
            const double allowed = std::max(target - solver.time(), 1e-30);
            solver.step(static_cast<Real>(allowed));
            const double dt = static_cast<double>(solver.last_dt());
            if (dt < 0.999 * allowed) { // a step the solver's stability limit chose, not the output time
                if (first_dt == 0.0) first_dt = dt;
                if (!(dt >= kMinStepRatio * first_dt))
                    throw Error("the time step fell to " + config::format_real(dt) + " s, below " +
                                config::format_real(kMinStepRatio) + " of the first step's " +
                                config::format_real(first_dt) + " s");
            }
            if (solver.steps() % 20 == 0) {
                if (std::string bad = solver.find_non_finite(); !bad.empty())
                    throw Error("non-finite " + bad);
            }
            progress.update(solver.steps(), solver.time(), dt, owner.particles());
            if (load && wall_now() - last_thread_check > kThreadCheckWall) {
                omp_set_num_threads(load->threads());
                last_thread_check = wall_now();
            }
            if (wall_now() - last_checkpoint > checkpoint_wait) {
                owner.write_checkpoint_now(outputs_done, next_output, wall_now());
                checkpoint_time = solver.time();
                last_checkpoint = wall_now();
                checkpoint_wait = spec.checkpoint_interval;
            }
        }
    } catch (const Error& e) {
        std::string detail = e.what();
        if (std::string bad = solver.find_non_finite(); !bad.empty()) detail = "non-finite " + bad;
        const bool unstable =
            detail.rfind("non-finite", 0) == 0 || detail.rfind("the time step fell", 0) == 0;
        failure = "the run stopped at step " + std::to_string(solver.steps()) +
                  ", t = " + config::format_real(solver.time()) + " s: " + detail +
                  " (outputs up to then are kept" +
                  (std::isfinite(checkpoint_time)
                       ? "; checkpoint.h5 at t = " + config::format_real(checkpoint_time) + " s is kept"
                       : std::string()) +
                  (unstable ? "; a run that went unstable needs a smaller sph.cfl or dx)" : ")");
    }
    progress.done();
    if (caught_signal)
        interrupt(owner, solver, caught_signal, checkpoint, checkpoint_time, outputs_done, next_output,
                  wall_now, steps_at_start, wall_before);
    if (!failure.empty()) {
        try {
            owner.finish("failed", failure, wall_now(), steps_at_start, wall_before);
        } catch (const Error& e) {
            failure += "; and the outputs could not all be written: " + std::string(e.what());
        }
        throw Error(failure);
    }
    RunSummary sum = owner.finish("complete", "", wall_now(), steps_at_start, wall_before);
    fs::remove(checkpoint); // only once every output is in place
    return sum;
}
} // namespace granval::sph::run_detail
