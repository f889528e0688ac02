#pragma once
// The profile-series contract (docs/formats.md): the one data form that joins libvision, libsph and compare.
// HDF5 group /profiles holding x [nx], t [nt], h [nt, nx], front [nt] (float64, SI) and attributes.
#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace granval {

inline constexpr std::int64_t kProfileSchemaVersion = 1;
/// Largest height a profile may hold (m): anything above is a unit or extraction error, not a deposit.
inline constexpr double kMaxHeight = 1000.0;

struct ProfileSeries {
    std::vector<double> x;     ///< m, positions along the tank floor, strictly increasing
    std::vector<double> t;     ///< s, time since release, strictly increasing
    std::vector<double> h;     ///< m, [nt * nx] row-major: h[it * nx + ix]; 0 = no grains, NaN = unknown
    std::vector<double> front; ///< m, [nt] position of the flow front (NaN = unknown)
    /// Optional [nt * nx] per-sample confidence in [0, 1] (empty when the source has none).
    std::vector<double> confidence;

    std::string source = "simulation"; ///< "experiment" or "simulation"
    double gate_x = 0.0;               ///< m, position of the gate (column face) at release
    int flow_direction = +1;           ///< +1: grains flow towards +x; -1: towards -x
    double t0 = 0.0;                   ///< s, release instant in the original clock (video or simulation)
    double column_height = std::numeric_limits<double>::quiet_NaN(); ///< m, H0 (optional)
    double column_length = std::numeric_limits<double>::quiet_NaN(); ///< m, L0 (optional)
    /// Free-text provenance: file, content hash, calibration, case, version, thresholds ...
    std::map<std::string, std::string> provenance;

    [[nodiscard]] std::size_t nx() const { return x.size(); }
    [[nodiscard]] std::size_t nt() const { return t.size(); }
    [[nodiscard]] double& h_at(std::size_t it, std::size_t ix) { return h[it * x.size() + ix]; }
    [[nodiscard]] double h_at(std::size_t it, std::size_t ix) const { return h[it * x.size() + ix]; }

    /// Runout at time index it: |front - gate_x| (the contract's definition).
    [[nodiscard]] double runout(std::size_t it) const;

    /// Checks shapes, monotonic axes, attribute values; throws granval::Error naming `where` and the field.
    void validate(const std::string& where) const;
};

/// Writes `series` as /profiles in a new HDF5 file, atomically (temporary name, then rename).
void write_profile_series(const std::filesystem::path& path, const ProfileSeries& series);

/// Reads and validates /profiles; throws granval::Error naming the file and the offending field,
/// including a schema_version or units other than this build's.
ProfileSeries read_profile_series(const std::filesystem::path& path);

/// Writes the series as CSV (t, x, h[, confidence]) in long form, plus a front column file alongside.
void write_profile_series_csv(const std::filesystem::path& path, const ProfileSeries& series);

} // namespace granval
