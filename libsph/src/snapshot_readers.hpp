#pragma once
// The readers behind particle_snapshots.hpp, one file per format (snapshot_csv.cpp, snapshot_vtk.cpp,
// snapshot_tecplot.cpp), and what they share: a snapshot as named per-particle fields, before the selection
// and the choice of x and y. Included by libsph/src only.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granval::sph::io::detail {

/// Named per-particle fields of one snapshot, before the selection and the choice of x and y.
struct RawSnapshot {
    std::string source;
    std::optional<double> time;
    std::size_t n = 0;
    std::map<std::string, std::vector<double>> fields; ///< lower-case names
};

// Text helpers of the readers: lower case, blanks trimmed, a whole file, a number for a message, the number
// at the start of a string, the last number in it (a time in a title or a file name).
std::string lower(std::string s);
std::string trim(const std::string& s);
std::string read_text(const std::filesystem::path& path);
std::string fmt(double v);
std::optional<double> parse_number(std::string_view s);
std::optional<double> last_number(const std::string& s);
/// A field by name (any case), or nullptr; the names present, for a message.
const std::vector<double>* find_field(const RawSnapshot& r, const std::string& name);
std::string field_names(const RawSnapshot& r);

/// One RawSnapshot per file (CSV), per Piece (VTK XML) or per zone whose title contains `zone_filter`
/// (Tecplot ASCII); granval::Error naming the file for anything malformed.
std::vector<RawSnapshot> read_csv(const std::filesystem::path& path);
std::vector<RawSnapshot> read_vtk_xml(const std::filesystem::path& path);
std::vector<RawSnapshot> read_tecplot(const std::filesystem::path& path, const std::string& zone_filter);

} // namespace granval::sph::io::detail
