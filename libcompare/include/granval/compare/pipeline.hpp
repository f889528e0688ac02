#pragma once
// What `granval compare` does, as one library call so `validate` and `sweep` reuse it: read the series,
// compare, assess the uncertainty, judge against the tolerances, write the report folder, refresh the index.
#include "granval/compare/scores.hpp"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace granval::compare {

struct ComparisonRequest {
    std::filesystem::path experiment, simulation, out;
    std::vector<std::filesystem::path> repeats; ///< further experiment repeats
    /// Further simulations and their dx (m; 0: the series' provenance "dx", as granval simulate writes it).
    std::vector<std::pair<std::filesystem::path, double>> resolutions;
    double dx = 0.0;            ///< m, particle spacing of the main simulation; 0: its provenance "dx"
    double assumed_order = 1.0; ///< p of the two-grid GCI
    /// Case or tolerance file; none: the simulation folder's case.resolved.toml when it has [validation].
    std::optional<std::filesystem::path> tolerances;
    bool require_tolerances = false; ///< fail (instead of "not judged") when no tolerances are found
    std::string case_name; ///< empty: the simulation's provenance "case", else the out folder's name
    std::optional<double> lag_range; ///< s; none: the tolerance file's validation.lag_range (0.1 without one)
    /// Collapse-duration threshold (fraction of H0 L0 per 0.1 s); none: validation.duration_threshold (0.01).
    std::optional<double> duration_threshold;
    /// Front-stop distance (m per 0.1 s); none: validation.front_stop_distance, else one camera pixel.
    std::optional<double> front_stop_distance;
    double grid_dx = 0.0;            ///< m, common grid spacing; 0: automatic
    std::optional<std::filesystem::path> index_root; ///< rewrite <root>/index.html afterwards
};

struct ComparisonTimings {
    double read = 0.0, compare = 0.0, uncertainty = 0.0, report = 0.0; ///< s
};

/// Runs the comparison and writes request.out/{scores.json, aligned.h5, timeseries.csv, index.html}.
/// Throws granval::Error on bad input (naming the file and what was expected).
Scores run_comparison(const ComparisonRequest& request, ComparisonTimings* timings = nullptr);

} // namespace granval::compare
