#pragma once
// The [validation] section of a case file: the tolerance each judged score must meet, and the comparison's
// options. add_validation_keys() is the schema fragment the case schema merges; load_tolerances() reads only
// the [validation] table of a case file (or of a file holding nothing else), so compare needs no solver
// schema.
#include "granval/core/collapse.hpp"
#include "granval/core/schema.hpp"

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace granval::compare {

/// The judged scores, in report order. Each is judged by the key "validation.<key>_max" against |value|.
const std::vector<std::string>& judged_metrics();

/// Adds the [validation] keys to a case schema: one required "<metric>_max" per judged metric, plus options.
void add_validation_keys(config::Schema& schema);

struct Tolerances {
    std::string source;                              ///< file they came from, for the report
    std::vector<std::pair<std::string, double>> max; ///< judged metric key -> largest accepted |value|
    double lag_range = 0.0;                          ///< s, validation.lag_range
    double duration_threshold = CollapseDurationOptions{}.threshold; ///< -, validation.duration_threshold
    double front_stop_distance =
        std::numeric_limits<double>::quiet_NaN(); ///< m, validation.front_stop_distance
    std::vector<double> profile_times; ///< s, validation.profile_times (empty: chosen automatically)
    double u_input = 0.0;              ///< -, validation.u_input
    double min_coverage = 0.8;         ///< -, validation.min_coverage
    std::string note;                  ///< validation.note: what the tolerances judge, for the report
    [[nodiscard]] std::optional<double> tolerance(std::string_view metric) const;
};

/// Tolerances from the [validation] table of TOML text; other tables are ignored. Throws granval::Error
/// naming `source` and every missing key when the table or any tolerance key is missing.
Tolerances parse_tolerances(std::string_view toml_text, const std::string& source);

/// parse_tolerances() of a file (case file, resolved case file or a tolerance file).
Tolerances load_tolerances(const std::filesystem::path& path);

} // namespace granval::compare
