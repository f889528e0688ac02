#pragma once
// A small JSON value with a writer and a strict parser: what scores.json needs, without a dependency.
// Numbers are doubles; a non-finite number is written as null (JSON has no NaN) and reads back as NaN.
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace granval {

class Json {
public:
    using Array = std::vector<Json>;
    using Object = std::vector<std::pair<std::string, Json>>; ///< keeps the order written

    Json() = default; // null
    Json(std::nullptr_t) {}
    Json(bool b) : v_(b) {}
    Json(double d) : v_(d) {}
    Json(int i) : v_(static_cast<double>(i)) {}
    Json(long i) : v_(static_cast<double>(i)) {}
    Json(unsigned long i) : v_(static_cast<double>(i)) {}
    Json(long long i) : v_(static_cast<double>(i)) {}
    Json(unsigned long long i) : v_(static_cast<double>(i)) {}
    Json(const char* s) : v_(std::string(s)) {}
    Json(std::string s) : v_(std::move(s)) {}
    Json(Array a) : v_(std::move(a)) {}
    Json(Object o) : v_(std::move(o)) {}
    static Json array() { return Json(Array{}); }
    static Json object() { return Json(Object{}); }
    static Json numbers(const std::vector<double>& v);

    [[nodiscard]] bool is_null() const { return std::holds_alternative<std::monostate>(v_); }
    [[nodiscard]] bool is_number() const { return std::holds_alternative<double>(v_); }
    [[nodiscard]] bool is_string() const { return std::holds_alternative<std::string>(v_); }
    [[nodiscard]] bool is_object() const { return std::holds_alternative<Object>(v_); }
    [[nodiscard]] bool is_array() const { return std::holds_alternative<Array>(v_); }

    /// Object member (inserted when missing on a non-const object).
    Json& operator[](std::string_view key);
    /// Member or nullptr.
    [[nodiscard]] const Json* find(std::string_view key) const;
    /// Member that must exist; throws granval::Error naming `where` and the key.
    [[nodiscard]] const Json& at(std::string_view key, std::string_view where = "JSON") const;
    void push_back(Json v);

    /// Number (null reads as NaN); throws on another type.
    [[nodiscard]] double number() const;
    [[nodiscard]] bool boolean() const;
    [[nodiscard]] const std::string& string() const;
    [[nodiscard]] const Array& items() const;
    [[nodiscard]] const Object& members() const;
    /// number(), or `fallback` when this is not a number.
    [[nodiscard]] double number_or(double fallback) const { return is_number() ? number() : fallback; }

    /// Text with `indent` spaces per level (0: one line).
    [[nodiscard]] std::string dump(int indent = 2) const;
    /// Parses text; throws granval::Error naming `where`, the line and column.
    static Json parse(std::string_view text, const std::string& where);

private:
    void write(std::string& out, int indent, int level) const;
    std::variant<std::monostate, bool, double, std::string, Array, Object> v_;
};

/// Escapes text for a JSON string literal (without the quotes).
std::string json_escape(std::string_view s);

} // namespace granval
