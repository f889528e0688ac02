#include "granval/core/json.hpp"

#include "granval/core/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace granval {

Json Json::numbers(const std::vector<double>& v) {
    Array a;
    a.reserve(v.size());
    for (double d : v)
        a.emplace_back(d);
    return Json(std::move(a));
}

Json& Json::operator[](std::string_view key) {
    if (is_null()) v_ = Object{};
    auto& o = std::get<Object>(v_);
    for (auto& [k, val] : o)
        if (k == key) return val;
    o.emplace_back(std::string(key), Json());
    return o.back().second;
}

const Json* Json::find(std::string_view key) const {
    if (!is_object()) return nullptr;
    for (const auto& [k, val] : std::get<Object>(v_))
        if (k == key) return &val;
    return nullptr;
}

const Json& Json::at(std::string_view key, std::string_view where) const {
    const Json* j = find(key);
    if (!j) throw Error(std::string(where) + ": key '" + std::string(key) + "' is missing");
    return *j;
}

void Json::push_back(Json v) {
    if (is_null()) v_ = Array{};
    std::get<Array>(v_).push_back(std::move(v));
}

double Json::number() const {
    if (is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!is_number()) throw Error("JSON: expected a number");
    return std::get<double>(v_);
}
bool Json::boolean() const {
    if (!std::holds_alternative<bool>(v_)) throw Error("JSON: expected true or false");
    return std::get<bool>(v_);
}
const std::string& Json::string() const {
    if (!is_string()) throw Error("JSON: expected a string");
    return std::get<std::string>(v_);
}
const Json::Array& Json::items() const {
    if (!is_array()) throw Error("JSON: expected an array");
    return std::get<Array>(v_);
}
const Json::Object& Json::members() const {
    if (!is_object()) throw Error("JSON: expected an object");
    return std::get<Object>(v_);
}

std::string json_escape(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\r':
            out += "\\r";
            break;
        case '\t':
            out += "\\t";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out;
}

void Json::write(std::string& out, int indent, int level) const {
    auto newline = [&](int lv) {
        if (indent <= 0) return;
        out += '\n';
        out.append(static_cast<std::size_t>(indent * lv), ' ');
    };
    if (is_null())
        out += "null";
    else if (auto b = std::get_if<bool>(&v_))
        out += *b ? "true" : "false";
    else if (auto d = std::get_if<double>(&v_)) {
        if (!std::isfinite(*d)) {
            out += "null";
        } else {
            char buf[32];
            auto r = std::to_chars(buf, buf + sizeof buf, *d);
            out.append(buf, r.ptr);
        }
    } else if (auto s = std::get_if<std::string>(&v_)) {
        out += '"' + json_escape(*s) + '"';
    } else if (auto a = std::get_if<Array>(&v_)) {
        const bool flat =
            std::all_of(a->begin(), a->end(), [](const Json& j) { return j.is_number() || j.is_null(); });
        out += '[';
        for (std::size_t i = 0; i < a->size(); ++i) {
            if (i) out += ',';
            if (!flat) newline(level + 1);
            (*a)[i].write(out, indent, level + 1);
        }
        if (!flat && !a->empty()) newline(level);
        out += ']';
    } else if (auto o = std::get_if<Object>(&v_)) {
        out += '{';
        for (std::size_t i = 0; i < o->size(); ++i) {
            if (i) out += ',';
            newline(level + 1);
            out += '"' + json_escape((*o)[i].first) + "\":";
            if (indent > 0) out += ' ';
            (*o)[i].second.write(out, indent, level + 1);
        }
        if (!o->empty()) newline(level);
        out += '}';
    }
}

std::string Json::dump(int indent) const {
    std::string out;
    write(out, indent, 0);
    return out;
}

namespace {

struct Parser {
    std::string_view s;
    const std::string& where;
    std::size_t i = 0;

    [[noreturn]] void fail(const std::string& what) const {
        std::size_t line = 1, col = 1;
        for (std::size_t k = 0; k < i && k < s.size(); ++k) {
            if (s[k] == '\n')
                ++line, col = 1;
            else
                ++col;
        }
        throw Error(where + ": invalid JSON at line " + std::to_string(line) + ", column " +
                    std::to_string(col) + ": " + what);
    }
    void skip() {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\n' || s[i] == '\t' || s[i] == '\r'))
            ++i;
    }
    bool literal(std::string_view w) {
        if (s.substr(i, w.size()) != w) return false;
        i += w.size();
        return true;
    }
    std::string str() {
        if (s[i] != '"') fail("expected a string");
        ++i;
        std::string out;
        while (i < s.size() && s[i] != '"') {
            char c = s[i++];
            if (c != '\\') {
                out += c;
                continue;
            }
            if (i >= s.size()) fail("unterminated escape");
            c = s[i++];
            switch (c) {
            case 'n':
                out += '\n';
                break;
            case 't':
                out += '\t';
                break;
            case 'r':
                out += '\r';
                break;
            case 'b':
                out += '\b';
                break;
            case 'f':
                out += '\f';
                break;
            case 'u': {
                if (i + 4 > s.size()) fail("short \\u escape");
                unsigned code = 0;
                auto r = std::from_chars(s.data() + i, s.data() + i + 4, code, 16);
                if (r.ptr != s.data() + i + 4) fail("bad \\u escape");
                i += 4;
                if (code < 0x80)
                    out += static_cast<char>(code);
                else if (code < 0x800) {
                    out += static_cast<char>(0xC0 | (code >> 6));
                    out += static_cast<char>(0x80 | (code & 0x3F));
                } else {
                    out += static_cast<char>(0xE0 | (code >> 12));
                    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
                    out += static_cast<char>(0x80 | (code & 0x3F));
                }
                break;
            }
            default:
                out += c;
            }
        }
        if (i >= s.size()) fail("unterminated string");
        ++i;
        return out;
    }
    Json value(int depth) {
        if (depth > 200) fail("nested too deeply");
        skip();
        if (i >= s.size()) fail("unexpected end");
        const char c = s[i];
        if (c == '{') {
            ++i;
            Json o = Json::object();
            skip();
            if (i < s.size() && s[i] == '}') return ++i, o;
            while (true) {
                skip();
                std::string k = str();
                skip();
                if (i >= s.size() || s[i] != ':') fail("expected ':'");
                ++i;
                o[k] = value(depth + 1);
                skip();
                if (i < s.size() && s[i] == ',') {
                    ++i;
                    continue;
                }
                if (i < s.size() && s[i] == '}') {
                    ++i;
                    return o;
                }
                fail("expected ',' or '}'");
            }
        }
        if (c == '[') {
            ++i;
            Json a = Json::array();
            skip();
            if (i < s.size() && s[i] == ']') return ++i, a;
            while (true) {
                a.push_back(value(depth + 1));
                skip();
                if (i < s.size() && s[i] == ',') {
                    ++i;
                    continue;
                }
                if (i < s.size() && s[i] == ']') {
                    ++i;
                    return a;
                }
                fail("expected ',' or ']'");
            }
        }
        if (c == '"') return Json(str());
        if (literal("true")) return Json(true);
        if (literal("false")) return Json(false);
        if (literal("null")) return Json();
        double d = 0.0;
        auto r = std::from_chars(s.data() + i, s.data() + s.size(), d);
        if (r.ec != std::errc() || r.ptr == s.data() + i) fail("unexpected character");
        i = static_cast<std::size_t>(r.ptr - s.data());
        return Json(d);
    }
};

} // namespace

Json Json::parse(std::string_view text, const std::string& where) {
    Parser p{text, where};
    Json v = p.value(0);
    p.skip();
    if (p.i != text.size()) p.fail("trailing characters");
    return v;
}

} // namespace granval
