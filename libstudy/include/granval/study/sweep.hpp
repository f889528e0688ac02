#pragma once
// Parameter sweeps for calibration: one case over a list or a grid of case-key values, each run simulated and
// compared, the scores tabulated. The scheduling (skip what is done, parallel children, MPI share) is
// run_jobs() in process.hpp; this header is the parameter side and the table.
#include "granval/study/process.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace granval::study {

struct SweepParameter {
    std::string key;                 ///< case key, "section.name"
    std::vector<std::string> values; ///< as TOML literals for --set
};

/// "section.key=v1,v2,v3" (a list) or "section.key=lo:hi:n" (n values evenly from lo to hi). Throws
/// granval::Error naming the text when it is neither.
SweepParameter parse_sweep_parameter(std::string_view text);

/// Every combination of the parameters' values (grid, the last parameter varying fastest), each as the
/// list of "key=value" overrides.
std::vector<std::vector<std::string>> expand_grid(const std::vector<SweepParameter>& parameters);

/// The parameters zipped (list): run i takes value i of each; all must have the same number of values.
std::vector<std::vector<std::string>> expand_list(const std::vector<SweepParameter>& parameters);

/// A folder name for run `index` with these overrides: "0003_k3=0.5_phi=30" (characters other than
/// [A-Za-z0-9._=-] replaced by '_', section prefixes dropped).
std::string run_name(std::size_t index, const std::vector<std::string>& overrides);

/// One row per run: the overrides, the run's state and its scores from <run>/compare/scores.json (empty cells
/// where missing), as CSV.
std::string sweep_table_csv(const std::vector<std::string>& run_dirs_relative,
                            const std::filesystem::path& sweep_dir,
                            const std::vector<std::vector<std::string>>& overrides);

} // namespace granval::study
