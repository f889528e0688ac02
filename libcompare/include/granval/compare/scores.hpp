#pragma once
// The scores of one comparison as a struct and as scores.json (schema in docs/compare.md, "scores.json").
#include "granval/compare/compare.hpp"
#include "granval/compare/tolerances.hpp"
#include "granval/core/json.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace granval::compare {

inline constexpr int kScoresSchemaVersion = 1;

struct ScoreEntry {
    std::string key;
    double value = 0.0;
    std::string unit;
    std::string doc;
    std::optional<double> tolerance; ///< largest accepted |value|; none: reported, not judged
    double coverage = 1.0;           ///< fraction of its samples finite in both series (Scalar::coverage)
    /// |value| <= tolerance; a NaN value (not computable, e.g. never settles) fails.
    [[nodiscard]] std::optional<bool> pass() const;
};

struct InputFile {
    std::string role; ///< "experiment", "simulation", "repeat", "resolution", "tolerances"
    std::string path;
    std::string sha256;
};

struct Scores {
    int schema_version = kScoresSchemaVersion;
    std::string case_name;
    std::string created_utc;      ///< ISO 8601
    std::string tolerance_source; ///< empty: not judged
    std::string tolerance_note;   ///< validation.note of the tolerance file (empty: none)
    std::vector<InputFile> inputs;
    std::vector<ScoreEntry> scores;
    double min_coverage = 0.0; ///< validation.min_coverage: a judged score below it makes "insufficient data"
    Json alignment;            ///< grid, frames, H0, A0, flow directions, fitted lag (reported only)
    Json uncertainty;          ///< repeats, GCI per metric, V&V 20 per quantity
    std::map<std::string, std::string>
        reproducibility; ///< commit, build type, version, t0 method, calibration
    Json provenance;     ///< each series' free-text provenance

    /// "insufficient data" when a judged score's coverage is below min_coverage, else "pass" when every
    /// judged score passes, "fail" when one fails, "not judged" without tolerances.
    [[nodiscard]] std::string verdict() const;
    [[nodiscard]] const ScoreEntry* find(std::string_view key) const;
};

/// Gathers the scores of a comparison; tolerances and uncertainty are optional.
Scores make_scores(const std::string& case_name, const Comparison& comparison, const Uncertainty* uncertainty,
                   const Tolerances* tolerances, std::vector<InputFile> inputs,
                   const ProfileSeries& experiment, const ProfileSeries& simulation);

Json to_json(const Scores& scores);
/// Throws granval::Error naming `where` and the key on a malformed or other-version document.
Scores scores_from_json(const Json& json, const std::string& where);

void write_scores(const std::filesystem::path& path, const Scores& scores);
Scores read_scores(const std::filesystem::path& path);

/// Commit, build type and version of this executable (facts fixed at build time).
std::map<std::string, std::string> build_facts();

/// Current UTC time, ISO 8601 ("2026-12-12T11:38:20Z").
std::string utc_now();

} // namespace granval::compare
