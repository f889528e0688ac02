#include "granval/core/schema.hpp"

#include "granval/core/error.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace granval::config {
namespace {

const char* kind_name(Kind k) {
    switch (k) {
    case Kind::Real: return "real";
    case Kind::Integer: return "integer";
    case Kind::Boolean: return "boolean";
    case Kind::String: return "string";
    case Kind::Choice: return "choice";
    case Kind::RealList: return "list of reals";
    case Kind::PointList: return "list of [x, y] points";
    }
    return "?";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string value_text(const Value& v) {
    struct Visitor {
        std::string operator()(double d) const { return format_real(d); }
        std::string operator()(std::int64_t i) const { return std::to_string(i); }
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(const std::string& s) const {
            std::string out = "\"";
            for (char c : s) {
                if (c == '"' || c == '\\') out += '\\';
                out += c;
            }
            return out + "\"";
        }
        std::string operator()(const std::vector<double>& l) const {
            std::string out = "[";
            for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + format_real(l[i]);
            return out + "]";
        }
    };
    return std::visit(Visitor{}, v);
}

std::string point_list_text(const std::vector<double>& l) {
    std::string out = "[";
    for (std::size_t i = 0; i + 1 < l.size(); i += 2)
        out += (i ? ", [" : "[") + format_real(l[i]) + ", " + format_real(l[i + 1]) + "]";
    return out + "]";
}

std::string spec_value_text(const KeySpec& spec, const Value& v) {
    if (spec.kind == Kind::PointList) return point_list_text(std::get<std::vector<double>>(v));
    return value_text(v);
}

void check_range(const KeySpec& spec, double v, const std::string& where) {
    // A key whose default is NaN ("not set") accepts NaN back, so resolved files read in again.
    if (std::isnan(v) && spec.default_value && std::holds_alternative<double>(*spec.default_value) &&
        std::isnan(std::get<double>(*spec.default_value)))
        return;
    if (std::isinf(v))
        throw Error(where + ": key '" + spec.key + "' = " + format_real(v) +
                    " is not a finite number; accepted: " + Schema::describe_range(spec));
    const bool below = spec.min && (spec.min_exclusive ? !(v > *spec.min) : !(v >= *spec.min));
    const bool above = spec.max && (spec.max_exclusive ? !(v < *spec.max) : !(v <= *spec.max));
    if (below || above || std::isnan(v))
        throw Error(where + ": key '" + spec.key + "' = " + format_real(v) + (spec.unit.empty() || spec.unit == "-" ? "" : " " + spec.unit) +
                    " is out of range; accepted: " + Schema::describe_range(spec));
}

// Converts one TOML node to the key's kind; throws with the key, the value and the expected type.
Value convert(const KeySpec& spec, const toml::node& node, const std::string& where) {
    auto wrong = [&](const std::string& found) -> Error {
        return Error(where + ": key '" + spec.key + "' = " + found + " has the wrong type; expected " +
                     kind_name(spec.kind) + (spec.kind == Kind::Choice ? " (" + Schema::describe_range(spec) + ")" : ""));
    };
    std::ostringstream shown;
    node.visit([&](auto&& v) { shown << v; });
    switch (spec.kind) {
    case Kind::Real: {
        double v;
        if (auto d = node.value_exact<double>()) v = *d;
        else if (auto i = node.value_exact<std::int64_t>()) v = static_cast<double>(*i);
        else throw wrong(shown.str());
        check_range(spec, v, where);
        return v;
    }
    case Kind::Integer: {
        auto i = node.value_exact<std::int64_t>();
        if (!i) throw wrong(shown.str());
        check_range(spec, static_cast<double>(*i), where);
        return *i;
    }
    case Kind::Boolean: {
        auto b = node.value_exact<bool>();
        if (!b) throw wrong(shown.str());
        return *b;
    }
    case Kind::String:
    case Kind::Choice: {
        auto s = node.value_exact<std::string>();
        if (!s) throw wrong(shown.str());
        if (spec.kind == Kind::Choice &&
            std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end())
            throw Error(where + ": key '" + spec.key + "' = \"" + *s + "\" is not accepted; " +
                        Schema::describe_range(spec));
        return *s;
    }
    case Kind::RealList:
    case Kind::PointList: {
        const toml::array* arr = node.as_array();
        if (!arr) throw wrong(shown.str());
        std::vector<double> out;
        auto number = [&](const toml::node& n) {
            if (auto d = n.value_exact<double>()) return *d;
            if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
            throw wrong(shown.str());
        };
        for (const toml::node& item : *arr) {
            if (spec.kind == Kind::PointList) {
                const toml::array* p = item.as_array();
                if (!p || p->size() != 2) throw wrong(shown.str());
                out.push_back(number(*p->get(0)));
                out.push_back(number(*p->get(1)));
            } else {
                out.push_back(number(item));
            }
        }
        for (double v : out) check_range(spec, v, where);
        return out;
    }
    }
    throw wrong(shown.str());
}

void flatten(const toml::table& table, const std::string& prefix, std::vector<std::pair<std::string, const toml::node*>>& out) {
    for (const auto& [k, node] : table) {
        std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const toml::table* sub = node.as_table()) flatten(*sub, key, out);
        else out.emplace_back(std::move(key), &node);
    }
}

[[noreturn]] void unknown_key(const Schema& schema, const std::string& key, const std::string& where) {
    std::string best;
    std::size_t best_d = 1000;
    for (const KeySpec& s : schema.keys()) {
        const std::size_t d = edit_distance(key, s.key);
        if (d < best_d) best_d = d, best = s.key;
    }
    std::string msg = where + ": unknown key '" + key + "'";
    if (best_d <= 3) msg += " (did you mean '" + best + "'?)";
    msg += "; every key is listed in docs/cases.md";
    throw Error(msg);
}

} // namespace

Schema& Schema::add(KeySpec spec) {
    if (find(spec.key)) throw Error("schema: key '" + spec.key + "' declared twice");
    keys_.push_back(std::move(spec));
    return *this;
}

const KeySpec* Schema::find(std::string_view key) const {
    for (const KeySpec& s : keys_)
        if (s.key == key) return &s;
    return nullptr;
}

std::string Schema::describe_range(const KeySpec& spec) {
    if (spec.kind == Kind::Choice) {
        std::string out = "one of: ";
        for (std::size_t i = 0; i < spec.choices.size(); ++i) out += (i ? ", " : "") + spec.choices[i];
        return out;
    }
    if (spec.kind == Kind::Boolean) return "true or false";
    if (spec.kind == Kind::String) return "any text";
    if (!spec.min && !spec.max) return "any";
    std::string out = spec.min ? (spec.min_exclusive ? "(" : "[") + format_real(*spec.min) : "(-inf";
    out += ", ";
    out += spec.max ? format_real(*spec.max) + (spec.max_exclusive ? ")" : "]") : "inf)";
    return out;
}

std::string Schema::markdown() const {
    std::ostringstream md;
    std::string section;
    for (const KeySpec& s : keys_) {
        const std::string sec = s.key.substr(0, s.key.rfind('.'));
        if (sec != section) {
            section = sec;
            md << "\n## [" << section << "]\n\n| key | type | unit | default | accepted | meaning |\n|---|---|---|---|---|---|\n";
        }
        std::string def = s.default_value ? spec_value_text(s, *s.default_value) : "required";
        std::string doc = s.doc;
        std::replace(doc.begin(), doc.end(), '|', '/');
        md << "| `" << s.key.substr(s.key.rfind('.') + 1) << "` | " << kind_name(s.kind) << " | "
           << (s.unit.empty() ? "" : s.unit) << " | `" << def << "` | " << describe_range(s) << " | " << doc << " |\n";
    }
    return md.str();
}

const Value& Config::get(std::string_view key, Kind expect) const {
    const auto it = values_.find(key);
    if (it == values_.end()) throw Error(source_ + ": key '" + std::string(key) + "' is not set");
    const KeySpec* spec = schema_->find(key);
    const bool compatible = spec->kind == expect || (expect == Kind::String && spec->kind == Kind::Choice) ||
                            (expect == Kind::RealList && spec->kind == Kind::PointList);
    if (!compatible) throw Error("internal: key '" + std::string(key) + "' read as " + kind_name(expect));
    return it->second;
}

double Config::real(std::string_view key) const { return std::get<double>(get(key, Kind::Real)); }
std::int64_t Config::integer(std::string_view key) const { return std::get<std::int64_t>(get(key, Kind::Integer)); }
bool Config::boolean(std::string_view key) const { return std::get<bool>(get(key, Kind::Boolean)); }
const std::string& Config::string(std::string_view key) const { return std::get<std::string>(get(key, Kind::String)); }
const std::vector<double>& Config::list(std::string_view key) const {
    return std::get<std::vector<double>>(get(key, Kind::RealList));
}
bool Config::given(std::string_view key) const {
    const auto it = given_.find(key);
    return it != given_.end() && it->second;
}

void Config::set(std::string_view key, Value value) {
    const KeySpec* spec = schema_->find(key);
    if (!spec) unknown_key(*schema_, std::string(key), source_);
    // Round-trip through TOML so that the same checks apply as for the file.
    toml::table t = toml::parse("v = " + value_text(value));
    values_[spec->key] = convert(*spec, *t.get("v"), source_);
    given_[spec->key] = true;
}

std::string Config::to_toml() const {
    std::ostringstream out;
    out << "# Resolved configuration (every key, defaults filled in) of " << source_ << "\n";
    std::string section;
    for (const KeySpec& s : schema_->keys()) {
        const auto it = values_.find(s.key);
        if (it == values_.end()) continue;
        const std::string sec = s.key.substr(0, s.key.rfind('.'));
        if (sec != section) {
            section = sec;
            out << "\n[" << section << "]\n";
        }
        out << s.key.substr(s.key.rfind('.') + 1) << " = " << spec_value_text(s, it->second);
        if (!s.unit.empty() && s.unit != "-") out << "  # " << s.unit;
        out << "\n";
    }
    return out.str();
}

Config parse(const Schema& schema, std::string_view text, const std::string& source_name,
             const std::vector<std::string>& overrides) {
    Config cfg;
    cfg.schema_ = &schema;
    cfg.source_ = source_name;
    toml::table root;
    try {
        root = toml::parse(text, source_name);
    } catch (const toml::parse_error& e) {
        std::ostringstream msg;
        msg << source_name << ": TOML syntax error at line " << e.source().begin.line << ", column "
            << e.source().begin.column << ": " << e.description();
        throw Error(msg.str());
    }
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    flatten(root, "", leaves);
    for (const auto& [key, node] : leaves) {
        const KeySpec* spec = schema.find(key);
        if (!spec) unknown_key(schema, key, source_name);
        cfg.values_[key] = convert(*spec, *node, source_name);
        cfg.given_[key] = true;
    }
    for (const std::string& ov : overrides) {
        const auto eq = ov.find('=');
        if (eq == std::string::npos || eq == 0)
            throw Error("--set '" + ov + "': expected section.key=value");
        const std::string key = ov.substr(0, eq);
        const std::string raw = ov.substr(eq + 1);
        const KeySpec* spec = schema.find(key);
        if (!spec) unknown_key(schema, key, "--set " + ov);
        toml::table t;
        try {
            t = toml::parse("v = " + raw);
        } catch (const toml::parse_error&) {
            t = toml::table{{"v", raw}}; // bare words are strings: --set sph.kernel=wendland_c2
        }
        if ((spec->kind == Kind::String || spec->kind == Kind::Choice) && !t.get("v")->is_string())
            t = toml::table{{"v", raw}};
        cfg.values_[key] = convert(*spec, *t.get("v"), "--set " + ov);
        cfg.given_[key] = true;
    }
    for (const KeySpec& s : schema.keys()) {
        if (cfg.values_.count(s.key)) continue;
        if (!s.default_value)
            throw Error(source_name + ": required key '" + s.key + "' is missing (" + s.doc + ")");
        cfg.values_[s.key] = *s.default_value;
        cfg.given_[s.key] = false;
    }
    return cfg;
}

Config load(const Schema& schema, const std::filesystem::path& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("case file '" + path.string() + "' cannot be read (missing or no permission)");
    std::ostringstream buf;
    buf << in.rdbuf();
    return parse(schema, buf.str(), "case file '" + path.string() + "'", overrides);
}

} // namespace granval::config
