#pragma once
// Parameter checks shared by the physical models: a value outside its accepted range is a granval::Error
// that names the case-file key, the value found and the range, so a user can mend the case file from the message alone.
#include "granval/core/error.hpp"
#include "granval/core/format.hpp"

#include <string>
#include <string_view>

namespace granval::sph::detail {

/// A value as the messages print it: up to 8 significant digits, no trailing zeros.
inline std::string format_number(double value) { return format_significant(value, 8); }

/// Throws granval::Error "KEY = VALUE UNIT is outside the accepted range RANGE" unless `ok`.
inline void require(bool ok, std::string_view key, double value, std::string_view unit,
                    std::string_view range) {
    if (ok) return;
    throw Error(std::string(key) + " = " + format_number(value) + (unit.empty() ? "" : " ") +
                std::string(unit) + " is outside the accepted range " + std::string(range));
}

/// lo < value < hi (NaN fails).
inline void require_between(std::string_view key, double value, double lo, double hi, std::string_view unit) {
    require(value > lo && value < hi, key, value, unit,
            "(" + format_number(lo) + ", " + format_number(hi) + ")" + (unit.empty() ? "" : " ") +
                std::string(unit));
}

/// value > 0 (NaN fails).
inline void require_positive(std::string_view key, double value, std::string_view unit) {
    require(value > 0, key, value, unit, "(0, inf)");
}

/// value >= 0 (NaN fails).
inline void require_non_negative(std::string_view key, double value, std::string_view unit) {
    require(value >= 0, key, value, unit, "[0, inf)");
}

} // namespace granval::sph::detail
