#include "granval/study/sweep.hpp"

#include "granval/compare/scores.hpp"
#include "granval/compare/tolerances.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <sstream>

namespace granval::study {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split(std::string_view s, char sep) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t p = s.find(sep, start);
        out.emplace_back(s.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start));
        if (p == std::string_view::npos) break;
        start = p + 1;
    }
    return out;
}

bool parse_double(const std::string& s, double& v) {
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string csv_cell(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

} // namespace

SweepParameter parse_sweep_parameter(std::string_view text) {
    const std::size_t eq = text.find('=');
    auto bad = [&](const std::string& why) {
        return Error("--param '" + std::string(text) + "': " + why +
                     "; expected section.key=v1,v2,... or section.key=lo:hi:n");
    };
    if (eq == std::string_view::npos || eq == 0) throw bad("no '='");
    SweepParameter p;
    p.key = std::string(text.substr(0, eq));
    if (p.key.find('.') == std::string::npos) throw bad("the key needs its section");
    const std::string rhs(text.substr(eq + 1));
    if (rhs.empty()) throw bad("no value");
    if (rhs.find(':') != std::string::npos) {
        const auto parts = split(rhs, ':');
        double lo = 0, hi = 0, n = 0;
        if (parts.size() != 3 || !parse_double(parts[0], lo) || !parse_double(parts[1], hi) ||
            !parse_double(parts[2], n) || n < 1 || n != static_cast<double>(static_cast<long>(n)))
            throw bad("a range is lo:hi:n with a whole n >= 1");
        const auto count = static_cast<std::size_t>(n);
        for (std::size_t i = 0; i < count; ++i)
            p.values.push_back(config::format_real(
                count == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(count - 1)));
    } else {
        for (std::string& v : split(rhs, ',')) {
            if (v.empty()) throw bad("an empty value");
            p.values.push_back(std::move(v));
        }
    }
    return p;
}

std::vector<std::vector<std::string>> expand_grid(const std::vector<SweepParameter>& params) {
    std::vector<std::vector<std::string>> runs{{}};
    for (const SweepParameter& p : params) {
        std::vector<std::vector<std::string>> next;
        for (const auto& r : runs)
            for (const std::string& v : p.values) {
                next.push_back(r);
                next.back().push_back(p.key + "=" + v);
            }
        runs = std::move(next);
    }
    if (params.empty()) runs.clear();
    return runs;
}

std::vector<std::vector<std::string>> expand_list(const std::vector<SweepParameter>& params) {
    std::vector<std::vector<std::string>> runs;
    if (params.empty()) return runs;
    const std::size_t n = params.front().values.size();
    for (const SweepParameter& p : params)
        if (p.values.size() != n)
            throw Error("sweep --list: parameter '" + p.key + "' has " + std::to_string(p.values.size()) +
                        " values, '" + params.front().key + "' has " + std::to_string(n) +
                        "; a list needs equal counts");
    for (std::size_t i = 0; i < n; ++i) {
        runs.emplace_back();
        for (const SweepParameter& p : params)
            runs.back().push_back(p.key + "=" + p.values[i]);
    }
    return runs;
}

std::string run_name(std::size_t index, const std::vector<std::string>& overrides) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04zu", index);
    std::string name = buf;
    for (const std::string& o : overrides) {
        const std::size_t eq = o.find('=');
        const std::string key = o.substr(0, eq);
        std::string part = key.substr(key.rfind('.') + 1) + o.substr(eq);
        for (char& c : part)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' ||
                  c == '-'))
                c = '_';
        name += "_" + part;
    }
    return name;
}

std::string sweep_table_csv(const std::vector<std::string>& run_dirs, const fs::path& sweep_dir,
                            const std::vector<std::vector<std::string>>& overrides) {
    std::vector<std::string> keys;
    if (!overrides.empty())
        for (const std::string& o : overrides.front())
            keys.push_back(o.substr(0, o.find('=')));
    std::vector<std::string> metrics = compare::judged_metrics();
    for (const char* extra : {"final_runout_sim", "final_height_sim", "collapse_duration_sim"})
        metrics.emplace_back(extra);
    std::ostringstream o;
    o << "run";
    for (const std::string& k : keys)
        o << ',' << csv_cell(k);
    o << ",state,verdict";
    for (const std::string& m : metrics)
        o << ',' << m;
    o << '\n';
    for (std::size_t i = 0; i < run_dirs.size(); ++i) {
        const fs::path dir = sweep_dir / run_dirs[i];
        o << csv_cell(run_dirs[i]);
        for (const std::string& ov : overrides[i])
            o << ',' << csv_cell(ov.substr(ov.find('=') + 1));
        const std::string state = fs::exists(dir / kCompleteMarker) ? "complete"
                                  : fs::exists(dir / kFailedMarker) ? "failed"
                                                                    : "missing";
        o << ',' << state;
        const fs::path scores = dir / "compare" / "scores.json";
        if (state == "complete" && fs::exists(scores)) {
            try {
                const compare::Scores s = compare::read_scores(scores);
                o << ',' << s.verdict();
                for (const std::string& m : metrics) {
                    const compare::ScoreEntry* e = s.find(m);
                    o << ',' << (e ? config::format_real(e->value) : "");
                }
            } catch (const Error& e) {
                o << "," << csv_cell(std::string("unreadable: ") + e.what());
                for (std::size_t k = 0; k < metrics.size(); ++k)
                    o << ',';
            }
        } else {
            o << ',';
            for (std::size_t k = 0; k < metrics.size(); ++k)
                o << ',';
        }
        o << '\n';
    }
    return o.str();
}

} // namespace granval::study
