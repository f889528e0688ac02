// Particle snapshots from CSV: x, y columns and a time per file or per row
// (particle_snapshots.hpp; what the readers share is in snapshot_readers.hpp).
#include "granval/core/error.hpp"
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

namespace granval::sph::io::detail {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(trim(cur));
    return out;
}

} // namespace

std::vector<RawSnapshot> read_csv(const std::filesystem::path& path) {
    std::istringstream in(read_text(path));
    std::string line;
    std::vector<std::string> names;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        for (auto& n : split_csv(t))
            names.push_back(lower(n));
        break;
    }
    if (names.empty()) throw Error("particle file '" + path.string() + "': no header line of column names");
    for (auto& n : names) // ParaView's CSV export names the coordinates Points:0, Points:1, Points:2
        if (n == "points:0")
            n = "x";
        else if (n == "points:1")
            n = "y";
        else if (n == "points:2")
            n = "z";
    std::ptrdiff_t time_col = -1;
    for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == "t" || names[c] == "time") time_col = static_cast<std::ptrdiff_t>(c);
    std::vector<RawSnapshot> out;
    while (std::getline(in, line)) {
        ++lineno;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        const auto cells = split_csv(t);
        if (cells.size() != names.size())
            throw Error("particle file '" + path.string() + "' line " + std::to_string(lineno) + ": " +
                        std::to_string(cells.size()) + " values, expected " + std::to_string(names.size()) +
                        " (one per column of the header)");
        std::vector<double> v(cells.size());
        for (std::size_t c = 0; c < cells.size(); ++c) {
            const auto num =
                lower(cells[c]) == "nan" ? std::optional<double>(std::nan("")) : parse_number(cells[c]);
            if (!num)
                throw Error("particle file '" + path.string() + "' line " + std::to_string(lineno) +
                            " column '" + names[c] + "': '" + cells[c] + "' is not a number");
            v[c] = *num;
        }
        std::optional<double> time;
        if (time_col >= 0) time = v[static_cast<std::size_t>(time_col)];
        if (out.empty() || (time_col >= 0 && !(out.back().time == time))) {
            RawSnapshot r;
            r.source = path.string() + (time_col >= 0 ? " (t = " + fmt(*time) + ")" : "");
            r.time = time;
            for (const auto& n : names)
                r.fields[n];
            out.push_back(std::move(r));
        }
        RawSnapshot& r = out.back();
        for (std::size_t c = 0; c < names.size(); ++c)
            r.fields[names[c]].push_back(v[c]);
        ++r.n;
    }
    if (out.empty()) {
        RawSnapshot r;
        r.source = path.string();
        for (const auto& n : names)
            r.fields[n];
        out.push_back(std::move(r));
    }
    return out;
}

} // namespace granval::sph::io::detail
