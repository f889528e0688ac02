#pragma once
// `granval simulate` as a library call: runs a case into an output folder with progress, checkpoints,
// interruption (SIGINT/SIGTERM) and resume. Non-template entry point; precision and kernel are chosen from
// the case (sph.precision, sph.kernel).
#include "granval/core/schema.hpp"

#include <filesystem>
#include <iosfwd>
#include <string>

namespace granval::sph {

struct RunOptions {
    std::filesystem::path out_dir;
    bool quiet = false;  ///< no progress lines
    bool resume = false; ///< continue from out_dir/checkpoint.h5
    bool force = false;  ///< start even when the estimate exceeds the limits (check_run_limits)
    std::string case_file; ///< for provenance
};

struct RunSummary {
    std::string status; ///< "complete"
    long steps = 0;
    double time = 0.0;      ///< s, simulated
    double wall_time = 0.0; ///< s
    std::size_t particles = 0;
    double particle_steps_per_second = 0.0;
};

/// Runs the case. Throws granval::Error for bad input or a diverged run (after writing what was computed,
/// with run.json saying "failed"), granval::Interrupted after a checkpoint on SIGINT/SIGTERM.
RunSummary run_simulation(const config::Config& cfg, const RunOptions& options);

} // namespace granval::sph
