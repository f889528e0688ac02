#include "granval/compare/tolerances.hpp"

#include "granval/core/error.hpp"
#include "granval/core/validation_keys.hpp"

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace granval::compare {

const std::vector<std::string>& judged_metrics() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const config::JudgedMetric& j : config::judged_metric_definitions())
            k.push_back(j.key);
        return k;
    }();
    return keys;
}

void add_validation_keys(config::Schema& schema) {
    config::add_validation_keys(schema, true);
}

std::optional<double> Tolerances::tolerance(std::string_view metric) const {
    for (const auto& [k, v] : max)
        if (k == metric) return v;
    return std::nullopt;
}

Tolerances parse_tolerances(std::string_view text, const std::string& source) {
    toml::table root;
    try {
        root = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        std::ostringstream msg;
        msg << source << ": TOML syntax error at line " << e.source().begin.line << ": " << e.description();
        throw Error(msg.str());
    }
    std::string missing;
    for (const config::JudgedMetric& j : config::judged_metric_definitions())
        missing += std::string(missing.empty() ? "" : ", ") + j.key + "_max";
    const toml::table* section = root["validation"].as_table();
    if (!section)
        throw Error(source + ": the [validation] section is missing; it must give the tolerance keys " +
                    missing + " (see docs/compare.md)");
    missing.clear();
    for (const config::JudgedMetric& j : config::judged_metric_definitions())
        if (!section->contains(std::string(j.key) + "_max"))
            missing += (missing.empty() ? "" : ", ") + std::string(j.key) + "_max";
    if (!missing.empty())
        throw Error(source + ": [validation] lacks the tolerance key(s) " + missing +
                    " (see docs/compare.md)");
    std::ostringstream only;
    only << toml::table{{"validation", *section}};
    config::Schema schema;
    add_validation_keys(schema);
    const config::Config cfg = config::parse(schema, only.str(), source);
    Tolerances t;
    t.source = source;
    for (const config::JudgedMetric& j : config::judged_metric_definitions())
        t.max.emplace_back(j.key, cfg.real(std::string("validation.") + j.key + "_max"));
    t.lag_range = cfg.real("validation.lag_range");
    t.duration_threshold = cfg.real("validation.duration_threshold");
    t.front_stop_distance = cfg.real("validation.front_stop_distance");
    t.profile_times = cfg.list("validation.profile_times");
    t.u_input = cfg.real("validation.u_input");
    t.min_coverage = cfg.real("validation.min_coverage");
    t.note = cfg.string("validation.note");
    return t;
}

Tolerances load_tolerances(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("tolerance file '" + path.string() + "' cannot be read (missing or no permission)");
    std::ostringstream buf;
    buf << in.rdbuf();
    return parse_tolerances(buf.str(), "'" + path.string() + "'");
}

} // namespace granval::compare
