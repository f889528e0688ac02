#pragma once
// Particle snapshots written by any particle code (SPH, MPM, DEM), read into positions and times, and turned
// into the contract's profile series with the same surface definition as granval's own runs
// (granval/sph/operators/surface_profile.hpp, docs/formats.md "Simulation profiles: definition").
//
// Formats (docs/formats.md, "granval profile"):
//   csv      a header line of column names; x and y (or ParaView's Points:0, Points:1) and an optional time
//            column (t or time); rows with equal time form one snapshot.
//   vtp      VTK XML PolyData (or UnstructuredGrid, points only): Points and PointData arrays in ascii,
//            inline base64 binary, or appended (raw or base64) form, uncompressed; the time from a FieldData
//            array TimeValue (or TIME, time).
//   tecplot  Tecplot ASCII zones in POINT or BLOCK packing; the time from SOLUTIONTIME or the last number in
//            the zone title (T="time 0.06").
// Each reader fails with granval::Error naming the file (and zone or line), the value and what was expected.
#include "granval/core/profile_series.hpp"

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace granval::sph::io {

/// One instant of one phase: particle centres (m) at `time` (s).
struct ParticleSnapshot {
    std::string source; ///< file, and zone or time where a file holds several snapshots
    double time = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> x, y;
};

/// Particles kept: those whose field `name` equals one of `values` (e.g. the authors' zone = 2).
struct FieldSelection {
    std::string name;
    std::vector<double> values;
};

struct SnapshotReadOptions {
    std::string format;                 ///< csv, vtp or tecplot; empty: from the file's extension
    std::vector<FieldSelection> select; ///< all must hold
    std::string zone;                   ///< Tecplot: keep zones whose title contains this text; empty: all
    std::string x_name = "x";           ///< column, array component or variable used as x
    std::string y_name = "y";           ///< ... and as y (the vertical)
    /// Time of a file that carries none (one snapshot per file).
    std::optional<double> time;
    /// Where a file carries no time: t = name_time_scale * (the last number in the file's name); NaN: off.
    double name_time_scale = std::numeric_limits<double>::quiet_NaN();
};

/// "name=v1,v2" as a selection; throws granval::Error naming the text.
FieldSelection parse_field_selection(const std::string& text);

/// The format of `path` as the readers name it (csv, vtp, tecplot), from `requested` or the extension
/// (.csv, .vtp/.vtu, .dat/.plt/.tec); throws granval::Error for anything else.
std::string snapshot_format(const std::filesystem::path& path, const std::string& requested);

/// All snapshots in one file, in file order.
std::vector<ParticleSnapshot> read_particle_snapshots(const std::filesystem::path& path,
                                                      const SnapshotReadOptions& options);

struct ProfileFromParticlesOptions {
    double particle_dx = 0.0; ///< m, particle spacing (each particle a dx square)
    double bin_dx = 0.0;      ///< m, profile bin width; 0: particle_dx
    double length = 0.0;      ///< m, the profile grid runs from 0 to length; 0: the farthest particle edge
    double gate_x = 0.0;      ///< m, the column face at release
    int flow_direction = +1;  ///< +1 or -1
    double max_gap = -1.0; ///< m, largest gap the front walks across; < 0: 2 particle_dx (as granval's runs)
    double column_height = std::numeric_limits<double>::quiet_NaN(); ///< m, H0 attribute; NaN: omitted
    double column_length = std::numeric_limits<double>::quiet_NaN(); ///< m, L0 attribute; NaN: omitted
};

/// The profile series of the snapshots, one profile per snapshot. Times must increase strictly; every
/// snapshot needs a time, at least one particle and finite coordinates. Throws granval::Error naming the
/// snapshot's source and the value otherwise.
ProfileSeries profile_series_from_snapshots(const std::vector<ParticleSnapshot>& snapshots,
                                            const ProfileFromParticlesOptions& options);

} // namespace granval::sph::io
