#pragma once
// Case files: a schema of every accepted key (type, unit, default, range, meaning), a loader that rejects
// unknown keys, wrong types and out-of-range values by name, command-line overrides, and the resolved
// configuration written back as TOML. The schema also generates docs/cases.md, so the documentation cannot
// drift from the code.
#include "granval/core/format.hpp"
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace granval::config {

enum class Kind { Real, Integer, Boolean, String, Choice, RealList, PointList };

using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

struct KeySpec {
    std::string key;  ///< dotted: "section.name"
    Kind kind = Kind::Real;
    std::string unit; ///< SI unit, "-" for dimensionless, "" where not a quantity
    std::string doc;
    std::optional<Value> default_value; ///< nullopt: the key is required
    std::optional<double> min;          ///< for Real/Integer (and each entry of lists)
    std::optional<double> max;
    bool min_exclusive = false;
    bool max_exclusive = false;
    std::vector<std::string> choices; ///< for Choice
};

class Schema {
public:
    Schema& add(KeySpec spec);
    [[nodiscard]] const KeySpec* find(std::string_view key) const;
    [[nodiscard]] const std::vector<KeySpec>& keys() const { return keys_; }
    /// Markdown reference of every key, grouped by section (what docs/cases.md holds).
    [[nodiscard]] std::string markdown() const;
    /// The accepted range as text, e.g. "(0, 0.5)" or "one of: wendland_c2, cubic_spline".
    [[nodiscard]] static std::string describe_range(const KeySpec& spec);

private:
    std::vector<KeySpec> keys_;
};

class Config {
public:
    [[nodiscard]] double real(std::string_view key) const;
    [[nodiscard]] std::int64_t integer(std::string_view key) const;
    [[nodiscard]] bool boolean(std::string_view key) const;
    [[nodiscard]] const std::string& string(std::string_view key) const;
    [[nodiscard]] const std::vector<double>& list(std::string_view key) const;
    /// True when the key was given in the file or an override (not defaulted).
    [[nodiscard]] bool given(std::string_view key) const;
    /// Source of the configuration, for messages ("case file 'x.toml'").
    [[nodiscard]] const std::string& source() const { return source_; }
    /// Every key with its resolved value, as TOML, in schema order.
    [[nodiscard]] std::string to_toml() const;
    /// Sets a value after loading (validated against the schema); used by shortcuts such as --dx.
    void set(std::string_view key, Value value);

    [[nodiscard]] const Schema& schema() const { return *schema_; }

private:
    friend Config parse(const Schema&, std::string_view, const std::string&, const std::vector<std::string>&);
    const Value& get(std::string_view key, Kind expect) const;
    const Schema* schema_ = nullptr;
    std::string source_;
    std::map<std::string, Value, std::less<>> values_;
    std::map<std::string, bool, std::less<>> given_;
};

/// Parses TOML text against the schema, then applies overrides "section.key=value" in order.
/// Throws granval::Error naming `source_name`, the key, the value and the accepted range.
Config parse(const Schema& schema, std::string_view toml_text, const std::string& source_name,
             const std::vector<std::string>& overrides = {});

/// Reads the case file at `path` (missing or unreadable: an error naming it) and parses it.
Config load(const Schema& schema, const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

/// Case files print numbers with the shared formatter (format.hpp): shortest text that reads back exactly.
using granval::format_real;

} // namespace granval::config
