#pragma once
// How granval writes numbers as text: exactly (case files, run.json, CAL files read them back) or to a number
// of significant digits (messages, reports). The one formatter every part uses.
#include <string>

namespace granval {

/// Shortest text that reads back to the same double ("0.1", "1e-05", "2.0"); "nan", "inf", "-inf".
std::string format_real(double v);

/// `digits` significant digits, no trailing zeros (printf's %g): "0.333333", "1.5e-07"; "nan", "inf", "-inf".
std::string format_significant(double v, int digits);

} // namespace granval
