#include "granval/core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace granval {

namespace {
const char* non_finite(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"); }
} // namespace

std::string format_real(double v) {
    if (!std::isfinite(v)) return non_finite(v);
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, res.ptr);
    if (s.find_first_of(".en") == std::string::npos) s += ".0";
    return s;
}

std::string format_significant(double v, int digits) {
    if (!std::isfinite(v)) return non_finite(v);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

} // namespace granval
