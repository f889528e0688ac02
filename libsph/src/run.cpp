// `granval simulate`: resolves the case, prepares the run folder and hands it to the runner of its kind and
// precision (water_runner.hpp, granular_runner.hpp; the shared time loop in run_loop.hpp; docs/formats.md).
#include "granular_runner.hpp"
#include "granval/sph/io/simulate.hpp"
#include "water_runner.hpp"

#include <iostream>
#include <omp.h>
#include <thread>

namespace granval::sph {

namespace fs = std::filesystem;
using namespace run_detail;

namespace {

template <class Real>
RunSummary run_with_precision(const config::Config& cfg, const CaseSpec& spec, const RunOptions& opt) {
    using Wendland = WendlandC2<2, Real>;
    using Cubic = CubicSpline<2, Real>;
    if (spec.submerged()) {
        if (spec.kernel == KernelKind::cubic_spline)
            return SoilRunner<2, Real, Cubic, TwoFluidSolver<2, Real, Cubic>>(cfg, spec, opt).run();
        return SoilRunner<2, Real, Wendland, TwoFluidSolver<2, Real, Wendland>>(cfg, spec, opt).run();
    }
    if (spec.soil.present) {
        if (spec.kernel == KernelKind::cubic_spline)
            return SoilRunner<2, Real, Cubic, SoilSolver<2, Real, Cubic>>(cfg, spec, opt).run();
        return SoilRunner<2, Real, Wendland, SoilSolver<2, Real, Wendland>>(cfg, spec, opt).run();
    }
    if (spec.kernel == KernelKind::cubic_spline)
        return Runner<2, Real, CubicSpline<2, Real>>(cfg, spec, opt).run();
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
    // A refused resume leaves the folder as it was, case.resolved.toml included.
    if (opt.resume) check_resume_case(opt.out_dir / "checkpoint.h5", cfg);
    const RunEstimate estimate = estimate_run(spec);
    if (!opt.force) check_run_limits(estimate, spec, cfg.source());
    if (!opt.resume) {
        for (const char* stale : {"run.json", "profiles.h5", "diagnostics.csv", "probes.csv", "particles.h5",
                                  "particles.xdmf", "checkpoint.h5"})
            fs::remove(opt.out_dir / stale);
    }
    write_text_atomic(opt.out_dir / "case.resolved.toml", cfg.to_toml());
    if (spec.threads > 0) omp_set_num_threads(spec.threads);
    if (threads_follow_load(spec)) { // the cores the other processes leave free (cpu_load.hpp)
        CpuLoadMonitor load(omp_get_num_procs());
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
        omp_set_num_threads(load.threads());
    }
    if (!opt.quiet)
        std::cerr << "granval: case '" << spec.name << "': about " << spec.estimated_particles
                  << (spec.submerged()    ? " soil and water"
                      : spec.soil.present ? " soil"
                                          : " water")
                  << " particles, dx = " << config::format_real(spec.dx) << " m, "
                  << (spec.soil.present && !spec.submerged()
                          ? std::string()
                          : "c0 = " + config::format_real(spec.sound_speed) + " m/s, ")
                  << omp_get_max_threads() << " threads, " << name(spec.precision) << "; estimated "
                  << describe_estimate(estimate) << "\n";
    if (spec.precision == Precision::float32) return run_with_precision<float>(cfg, spec, opt);
    return run_with_precision<double>(cfg, spec, opt);
}

} // namespace granval::sph
