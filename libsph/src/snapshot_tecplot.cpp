// Particle snapshots from Tecplot ASCII POINT and BLOCK zones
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

bool starts_with_keyword(const std::string& t, const char* kw) {
    const std::size_t n = std::strlen(kw);
    if (t.size() < n || lower(t.substr(0, n)) != lower(std::string(kw))) return false;
    return t.size() == n || !std::isalnum(static_cast<unsigned char>(t[n]));
}

bool is_record_keyword(const std::string& t) {
    for (const char* kw :
         {"ZONE", "VARIABLES", "TITLE", "TEXT", "GEOMETRY", "FILETYPE", "DATASETAUXDATA", "VARAUXDATA"})
        if (starts_with_keyword(t, kw)) return true;
    return false;
}

/// Names of a VARIABLES record: quoted names, or names separated by commas or blanks.
std::vector<std::string> variable_names(const std::string& text) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false, any = false;
    for (char c : text) {
        if (c == '"') {
            if (quoted) {
                out.push_back(lower(trim(cur)));
                cur.clear();
                any = false;
            }
            quoted = !quoted;
        } else if (quoted) {
            cur += c;
        } else if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
            if (any) out.push_back(lower(trim(cur)));
            cur.clear();
            any = false;
        } else {
            cur += c;
            any = true;
        }
    }
    if (any) out.push_back(lower(trim(cur)));
    return out;
}

/// KEY=VALUE pairs of a ZONE record (keys upper-case; T's quoted value unquoted).
std::map<std::string, std::string> zone_attributes(const std::string& text) {
    std::map<std::string, std::string> out;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ','))
            ++i;
        const std::size_t eq = text.find('=', i);
        if (eq == std::string::npos) break;
        std::string key = trim(text.substr(i, eq - i));
        std::transform(key.begin(), key.end(), key.begin(),
                       [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
        std::size_t v = eq + 1;
        while (v < text.size() && std::isspace(static_cast<unsigned char>(text[v])))
            ++v;
        std::string value;
        if (v < text.size() && text[v] == '"') {
            const std::size_t e = text.find('"', v + 1);
            value = text.substr(v + 1, (e == std::string::npos ? text.size() : e) - v - 1);
            i = e == std::string::npos ? text.size() : e + 1;
        } else if (v < text.size() && text[v] == '(') {
            const std::size_t e = text.find(')', v);
            value = text.substr(v + 1, (e == std::string::npos ? text.size() : e) - v - 1);
            i = e == std::string::npos ? text.size() : e + 1;
        } else {
            std::size_t e = v;
            while (e < text.size() && text[e] != ',' && !std::isspace(static_cast<unsigned char>(text[e])))
                ++e;
            value = text.substr(v, e - v);
            i = e;
        }
        out[key] = value;
    }
    return out;
}

} // namespace

std::vector<RawSnapshot> read_tecplot(const std::filesystem::path& path, const std::string& zone_filter) {
    const std::string text = read_text(path);
    const std::string file = "particle file '" + path.string() + "'";
    std::vector<std::string> lines;
    {
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);)
            lines.push_back(l);
    }
    std::vector<std::string> vars;
    std::vector<RawSnapshot> out;
    std::size_t zones = 0;
    for (std::size_t li = 0; li < lines.size();) {
        const std::string t = trim(lines[li]);
        if (t.empty() || t[0] == '#') {
            ++li;
            continue;
        }
        if (starts_with_keyword(t, "VARIABLES")) {
            std::string rec = t.substr(t.find('=') == std::string::npos ? 9 : t.find('=') + 1);
            ++li;
            while (li < lines.size()) { // continuation lines of quoted names
                const std::string c = trim(lines[li]);
                if (c.empty() || c[0] != '"') break;
                rec += " " + c;
                ++li;
            }
            vars = variable_names(rec);
            continue;
        }
        if (!starts_with_keyword(t, "ZONE")) {
            if (is_record_keyword(t)) {
                ++li;
                continue;
            }
            throw Error(file + " line " + std::to_string(li + 1) + ": data outside a ZONE ('" +
                        t.substr(0, 40) + "')");
        }
        // ZONE record, possibly over several lines until the data (a line starting with a number).
        std::string rec = t.substr(4);
        const std::size_t zone_line = li + 1;
        ++li;
        while (li < lines.size()) {
            const std::string c = trim(lines[li]);
            if (c.empty()) {
                ++li;
                continue;
            }
            if (std::isdigit(static_cast<unsigned char>(c[0])) || c[0] == '-' || c[0] == '+' || c[0] == '.' ||
                is_record_keyword(c))
                break;
            rec += " " + c;
            ++li;
        }
        const auto za = zone_attributes(rec);
        const std::string title = za.count("T") ? trim(za.at("T")) : "";
        const std::string where = file + " zone " + std::to_string(zones) +
                                  (title.empty() ? "" : " '" + title + "'") + " (line " +
                                  std::to_string(zone_line) + ")";
        ++zones;
        if (vars.empty()) throw Error(where + ": no VARIABLES record before the zone");
        if (za.count("N") || za.count("NODES") ||
            (za.count("ZONETYPE") && lower(za.at("ZONETYPE")) != "ordered"))
            throw Error(where + ": finite-element zone; particle data are read from ordered (I) zones");
        auto count_of = [&](const char* k) -> std::size_t {
            if (!za.count(k)) return 1;
            const auto v = parse_number(za.at(k));
            if (!v || *v < 0 || *v != std::floor(*v))
                throw Error(where + ": " + std::string(k) + "=" + za.at(k) + " is not a count");
            return static_cast<std::size_t>(*v);
        };
        if (!za.count("I")) throw Error(where + ": no I= (point count)");
        const std::size_t n = count_of("I") * count_of("J") * count_of("K");
        std::string packing = za.count("DATAPACKING") ? za.at("DATAPACKING")
                              : za.count("F")         ? za.at("F")
                                                      : "POINT";
        packing = lower(packing);
        if (packing != "point" && packing != "block")
            throw Error(where + ": packing '" + packing + "', expected POINT or BLOCK");
        // The zone's numbers, up to the next record.
        std::vector<double> values;
        values.reserve(n * vars.size());
        for (; li < lines.size(); ++li) {
            const std::string c = trim(lines[li]);
            if (!c.empty() && is_record_keyword(c)) break;
            if (c.empty() || c[0] == '#') continue;
            std::istringstream in(c);
            for (std::string tok; in >> tok;) {
                const auto v = lower(tok) == "nan" ? std::optional<double>(std::nan("")) : parse_number(tok);
                if (!v)
                    throw Error(where + " line " + std::to_string(li + 1) + ": '" + tok +
                                "' is not a number");
                values.push_back(*v);
            }
        }
        const bool keep = zone_filter.empty() || title.find(zone_filter) != std::string::npos;
        if (!keep) continue;
        RawSnapshot r;
        r.source =
            path.string() + " zone " + std::to_string(zones - 1) + (title.empty() ? "" : " '" + title + "'");
        r.n = n;
        if (za.count("SOLUTIONTIME")) {
            const auto st = parse_number(za.at("SOLUTIONTIME"));
            if (!st) throw Error(where + ": SOLUTIONTIME=" + za.at("SOLUTIONTIME") + " is not a number");
            r.time = st;
        } else if (!title.empty()) {
            r.time = last_number(title);
        }
        const std::size_t nvar = vars.size();
        if (packing == "point") {
            if (values.size() != n * nvar)
                throw Error(where + ": " + std::to_string(values.size()) + " values, expected " +
                            std::to_string(n * nvar) + " (" + std::to_string(n) + " points x " +
                            std::to_string(nvar) + " variables, POINT packing)");
            for (std::size_t v = 0; v < nvar; ++v) {
                auto& f = r.fields[vars[v]];
                f.resize(n);
                for (std::size_t i = 0; i < n; ++i)
                    f[i] = values[i * nvar + v];
            }
        } else {
            // BLOCK: one variable after the other. A writer may declare variables it never writes (the
            // authors' dumps name psi without its block); only whole blocks are kept, and a partial block
            // or a field used later but absent is an error.
            if (values.size() % n != 0 || values.size() > n * nvar)
                throw Error(where + ": " + std::to_string(values.size()) + " values, expected " +
                            std::to_string(n * nvar) + " (" + std::to_string(n) + " points x " +
                            std::to_string(nvar) + " variables, BLOCK packing)");
            for (std::size_t v = 0; v < values.size() / std::max<std::size_t>(n, 1); ++v)
                r.fields[vars[v]].assign(values.begin() + static_cast<std::ptrdiff_t>(v * n),
                                         values.begin() + static_cast<std::ptrdiff_t>((v + 1) * n));
        }
        out.push_back(std::move(r));
    }
    if (zones == 0) throw Error(file + ": no ZONE record (not Tecplot ASCII)");
    if (out.empty()) throw Error(file + ": no zone title contains '" + zone_filter + "'");
    return out;
}

} // namespace granval::sph::io::detail
