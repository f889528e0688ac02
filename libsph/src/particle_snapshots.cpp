#include "granval/sph/io/particle_snapshots.hpp"

#include "granval/core/error.hpp"
#include "granval/core/format.hpp"
#include "granval/sph/base/particles.hpp"
#include "granval/sph/operators/surface_profile.hpp"
#include "snapshot_readers.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace granval::sph::io {
namespace detail {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("particle file '" + path.string() + "' cannot be opened");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string fmt(double v) { return format_significant(v, 10); }

/// A number at the start of `s` (after blanks), or nullopt.
std::optional<double> parse_number(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
        s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size()) return std::nullopt;
    return v;
}

/// The last decimal number in `s` (digits with an optional fraction and exponent), or nullopt.
std::optional<double> last_number(const std::string& s) {
    std::optional<double> found;
    for (std::size_t i = 0; i < s.size();) {
        if (!std::isdigit(static_cast<unsigned char>(s[i]))) {
            ++i;
            continue;
        }
        std::size_t j = i;
        if (j > 0 && (s[j - 1] == '-' || s[j - 1] == '.')) --j;
        if (j > 0 && s[j] == '.' && s[j - 1] == '-') --j;
        std::size_t k = i;
        while (k < s.size() && (std::isdigit(static_cast<unsigned char>(s[k])) || s[k] == '.'))
            ++k;
        if (k + 1 < s.size() && (s[k] == 'e' || s[k] == 'E') &&
            (std::isdigit(static_cast<unsigned char>(s[k + 1])) ||
             ((s[k + 1] == '-' || s[k + 1] == '+') && k + 2 < s.size() &&
              std::isdigit(static_cast<unsigned char>(s[k + 2]))))) {
            k += 2;
            while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])))
                ++k;
        }
        if (auto v = parse_number(std::string_view(s).substr(j, k - j))) found = v;
        i = k;
    }
    return found;
}

const std::vector<double>* find_field(const RawSnapshot& r, const std::string& name) {
    const auto it = r.fields.find(lower(name));
    return it == r.fields.end() ? nullptr : &it->second;
}

std::string field_names(const RawSnapshot& r) {
    std::string s;
    for (const auto& [k, v] : r.fields)
        s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? "none" : s;
}

} // namespace detail

using namespace detail;

FieldSelection parse_field_selection(const std::string& text) {
    const auto eq = text.find('=');
    FieldSelection sel;
    if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size())
        throw Error("selection '" + text + "': expected name=value[,value...], e.g. zone=2");
    sel.name = lower(trim(text.substr(0, eq)));
    std::stringstream ss(text.substr(eq + 1));
    for (std::string item; std::getline(ss, item, ',');) {
        const auto v = parse_number(item);
        if (!v) throw Error("selection '" + text + "': '" + trim(item) + "' is not a number");
        sel.values.push_back(*v);
    }
    return sel;
}

std::string snapshot_format(const std::filesystem::path& path, const std::string& requested) {
    if (!requested.empty()) {
        const std::string f = lower(requested);
        if (f == "csv" || f == "vtp" || f == "tecplot") return f;
        throw Error("format '" + requested + "' for '" + path.string() + "', expected csv, vtp or tecplot");
    }
    const std::string ext = lower(path.extension().string());
    if (ext == ".csv" || ext == ".txt") return "csv";
    if (ext == ".vtp" || ext == ".vtu") return "vtp";
    if (ext == ".dat" || ext == ".plt" || ext == ".tec") return "tecplot";
    throw Error("particle file '" + path.string() + "': unknown format (extension '" + ext +
                "'); expected .csv, .vtp/.vtu or .dat/.plt/.tec, or name it with --format");
}

std::vector<ParticleSnapshot> read_particle_snapshots(const std::filesystem::path& path,
                                                      const SnapshotReadOptions& opt) {
    const std::string format = snapshot_format(path, opt.format);
    if (!std::filesystem::is_regular_file(path))
        throw Error("particle file '" + path.string() + "' does not exist");
    std::vector<RawSnapshot> raw = format == "csv"   ? read_csv(path)
                                   : format == "vtp" ? read_vtk_xml(path)
                                                     : read_tecplot(path, opt.zone);
    std::optional<double> file_time = opt.time;
    if (!file_time && std::isfinite(opt.name_time_scale))
        if (const auto v = last_number(path.stem().string())) file_time = opt.name_time_scale * *v;
    std::vector<ParticleSnapshot> out;
    for (RawSnapshot& r : raw) {
        ParticleSnapshot s;
        s.source = r.source;
        if (r.time)
            s.time = *r.time;
        else if (file_time && raw.size() == 1)
            s.time = *file_time;
        else
            throw Error("snapshot " + r.source + ": no time (expected " +
                        (format == "csv"   ? std::string("a t or time column")
                         : format == "vtp" ? std::string("a FieldData TimeValue array")
                                           : std::string("SOLUTIONTIME or a number in the zone title")) +
                        ", or give it with --time or --time-from-name)");
        const auto* xs = find_field(r, opt.x_name);
        const auto* ys = find_field(r, opt.y_name);
        if (!xs || !ys)
            throw Error("snapshot " + r.source + ": no field '" + (xs ? opt.y_name : opt.x_name) +
                        "' (fields: " + field_names(r) + ")");
        std::vector<const std::vector<double>*> sel_fields;
        for (const auto& sel : opt.select) {
            const auto* f = find_field(r, sel.name);
            if (!f)
                throw Error("snapshot " + r.source + ": selection field '" + sel.name +
                            "' not present (fields: " + field_names(r) + ")");
            sel_fields.push_back(f);
        }
        for (std::size_t i = 0; i < r.n; ++i) {
            bool keep = true;
            for (std::size_t k = 0; k < opt.select.size() && keep; ++k) {
                const double v = (*sel_fields[k])[i];
                keep = std::any_of(opt.select[k].values.begin(), opt.select[k].values.end(),
                                   [&](double w) { return v == w; });
            }
            if (!keep) continue;
            s.x.push_back((*xs)[i]);
            s.y.push_back((*ys)[i]);
        }
        out.push_back(std::move(s));
    }
    return out;
}

ProfileSeries profile_series_from_snapshots(const std::vector<ParticleSnapshot>& snaps,
                                            const ProfileFromParticlesOptions& opt) {
    if (!(opt.particle_dx > 0.0) || !std::isfinite(opt.particle_dx))
        throw Error("particle spacing --dx = " + fmt(opt.particle_dx) + " m, expected > 0");
    if (opt.flow_direction != 1 && opt.flow_direction != -1)
        throw Error("flow direction " + std::to_string(opt.flow_direction) + ", expected +1 or -1");
    if (snaps.empty()) throw Error("no particle snapshots to convert");
    const double bin_dx = opt.bin_dx > 0.0 ? opt.bin_dx : opt.particle_dx;
    const double max_gap = opt.max_gap >= 0.0 ? opt.max_gap : 2.0 * opt.particle_dx;
    double length = opt.length;
    for (std::size_t k = 0; k < snaps.size(); ++k) {
        const ParticleSnapshot& s = snaps[k];
        if (!std::isfinite(s.time))
            throw Error("snapshot " + s.source + ": time " + fmt(s.time) + " is not finite");
        if (k > 0 && !(s.time > snaps[k - 1].time))
            throw Error("snapshot " + s.source + " at t = " + fmt(s.time) + " s follows " +
                        snaps[k - 1].source + " at t = " + fmt(snaps[k - 1].time) +
                        " s: snapshots must be in increasing time order");
        if (s.x.empty())
            throw Error("snapshot " + s.source + ": no particles" + " (after the selection, if any)");
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
                throw Error("snapshot " + s.source + ": particle " + std::to_string(i) + " at (" +
                            fmt(s.x[i]) + ", " + fmt(s.y[i]) + "): coordinates must be finite");
        if (opt.length <= 0.0)
            for (double x : s.x)
                length = std::max(length, x + 0.5 * opt.particle_dx);
    }
    const std::vector<double> grid = profile_grid(length, bin_dx);
    if (grid.empty())
        throw Error("profile grid of length " + fmt(length) + " m has no bin of " + fmt(bin_dx) + " m");
    ProfileSeries out;
    out.x = grid;
    out.source = "simulation";
    out.gate_x = opt.gate_x;
    out.flow_direction = opt.flow_direction;
    out.column_height = opt.column_height;
    out.column_length = opt.column_length;
    for (const ParticleSnapshot& s : snaps) {
        ParticleSet<2, double> set;
        for (std::size_t i = 0; i < s.x.size(); ++i)
            set.add(Vec<2, double>{s.x[i], s.y[i]}, 0.0, 0.0, static_cast<std::int64_t>(i));
        const SurfaceProfile p = surface_profile(set, bin_dx, grid.size(), opt.particle_dx, opt.gate_x,
                                                 opt.flow_direction, max_gap);
        out.t.push_back(s.time);
        out.h.insert(out.h.end(), p.h.begin(), p.h.end());
        out.front.push_back(p.front);
    }
    out.provenance["source_files"] =
        snaps.front().source + (snaps.size() > 1 ? " ... " + snaps.back().source : "");
    out.provenance["snapshots"] = std::to_string(snaps.size());
    out.provenance["dx"] = fmt(opt.particle_dx);
    out.provenance["definition"] =
        "h = bin mean of the silhouette of the particles' dx squares (granval profile); docs/formats.md";
    return out;
}

} // namespace granval::sph::io
