#include "granval/core/collapse.hpp"

#include "granval/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granval {
namespace {

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

// Height at time tq and position index ix, linear in time between stored profiles.
double height_at_time(const ProfileSeries& s, double tq, std::size_t ix) {
    const auto it = std::upper_bound(s.t.begin(), s.t.end(), tq);
    if (it == s.t.begin()) return finite_or_zero(s.h_at(0, ix));
    if (it == s.t.end()) return finite_or_zero(s.h_at(s.nt() - 1, ix));
    const std::size_t j = static_cast<std::size_t>(it - s.t.begin());
    const double w = (tq - s.t[j - 1]) / (s.t[j] - s.t[j - 1]);
    return (1.0 - w) * finite_or_zero(s.h_at(j - 1, ix)) + w * finite_or_zero(s.h_at(j, ix));
}

} // namespace

double front_at_thickness(const ProfileSeries& s, std::size_t it, double thickness, double max_gap) {
    if (!(thickness > 0.0))
        throw Error("front at thickness: thickness must be > 0 m, got " + std::to_string(thickness));
    if (!(max_gap >= 0.0))
        throw Error("front at thickness: max_gap must be >= 0 m, got " + std::to_string(max_gap));
    if (it >= s.nt())
        throw Error("front at thickness: profile " + std::to_string(it) + " of " + std::to_string(s.nt()));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto n = static_cast<std::ptrdiff_t>(s.nx());
    if (n == 0) return nan;
    const int dir = s.flow_direction >= 0 ? 1 : -1;
    std::ptrdiff_t k = 0; // the sample nearest the gate
    for (std::ptrdiff_t i = 1; i < n; ++i)
        if (std::abs(s.x[static_cast<std::size_t>(i)] - s.gate_x) <
            std::abs(s.x[static_cast<std::size_t>(k)] - s.gate_x))
            k = i;
    auto h = [&](std::ptrdiff_t i) { return finite_or_zero(s.h_at(it, static_cast<std::size_t>(i))); };
    auto x = [&](std::ptrdiff_t i) { return s.x[static_cast<std::size_t>(i)]; };
    if (h(k) < thickness) return nan;
    std::ptrdiff_t last = k;
    for (std::ptrdiff_t i = k + dir; i >= 0 && i < n; i += dir) {
        if (std::abs(x(i) - x(last)) > max_gap + std::abs(x(i) - x(i - dir)) + 1e-12) break; // gap too long
        if (h(i) >= thickness) last = i;
    }
    const std::ptrdiff_t next = last + dir;
    if (next < 0 || next >= n) return x(last);
    const double w = (h(last) - thickness) / (h(last) - h(next)); // h(next) < thickness <= h(last)
    return x(last) + w * (x(next) - x(last));
}

double profile_area(const ProfileSeries& s, std::size_t it) {
    double area = 0.0;
    for (std::size_t ix = 1; ix < s.nx(); ++ix)
        area += 0.5 * (finite_or_zero(s.h_at(it, ix)) + finite_or_zero(s.h_at(it, ix - 1))) * (s.x[ix] - s.x[ix - 1]);
    return area;
}

CollapseDuration collapse_duration(const ProfileSeries& s, const CollapseDurationOptions& opt) {
    if (!(opt.interval > 0.0)) throw Error("collapse duration: interval must be > 0 s, got " + std::to_string(opt.interval));
    if (!(opt.threshold > 0.0)) throw Error("collapse duration: threshold must be > 0, got " + std::to_string(opt.threshold));
    if (!(opt.min_quiet >= 0.0)) throw Error("collapse duration: min_quiet must be >= 0 s, got " + std::to_string(opt.min_quiet));
    CollapseDuration out{std::numeric_limits<double>::quiet_NaN(), {}, {}, 0.0};
    if (s.nt() == 0) return out;
    out.reference_area = (std::isfinite(s.column_height) && std::isfinite(s.column_length))
                             ? s.column_height * s.column_length
                             : profile_area(s, 0);
    if (!(out.reference_area > 0.0)) return out;
    const double t_last = s.t.back();
    for (std::size_t it = 0; it < s.nt() && s.t[it] + opt.interval <= t_last + 1e-12; ++it) {
        const double t1 = s.t[it] + opt.interval;
        double swept = 0.0;
        double prev = std::abs(height_at_time(s, t1, 0) - finite_or_zero(s.h_at(it, 0)));
        for (std::size_t ix = 1; ix < s.nx(); ++ix) {
            const double d = std::abs(height_at_time(s, t1, ix) - finite_or_zero(s.h_at(it, ix)));
            swept += 0.5 * (d + prev) * (s.x[ix] - s.x[ix - 1]);
            prev = d;
        }
        out.t.push_back(s.t[it]);
        out.change.push_back(swept / out.reference_area);
    }
    // The last time after which every change stays below the threshold.
    std::size_t k = out.change.size();
    while (k > 0 && out.change[k - 1] < opt.threshold) --k;
    if (k < out.change.size() && t_last - out.t[k] >= opt.min_quiet - 1e-12) out.duration = out.t[k];
    return out;
}

FrontStop front_stop_duration(const ProfileSeries& s, const FrontStopOptions& opt) {
    if (!(opt.interval > 0.0))
        throw Error("front stop: interval must be > 0 s, got " + std::to_string(opt.interval));
    if (!(opt.distance > 0.0) || !std::isfinite(opt.distance))
        throw Error("front stop: distance must be > 0 m, got " + std::to_string(opt.distance));
    if (!(opt.min_quiet >= 0.0))
        throw Error("front stop: min_quiet must be >= 0 s, got " + std::to_string(opt.min_quiet));
    FrontStop out{std::numeric_limits<double>::quiet_NaN(), {}, {}};
    if (s.nt() == 0) return out;
    auto front_at = [&](double tq) {
        const auto it = std::upper_bound(s.t.begin(), s.t.end(), tq);
        if (it == s.t.begin()) return s.front.front();
        if (it == s.t.end()) return s.front.back();
        const std::size_t j = static_cast<std::size_t>(it - s.t.begin());
        const double w = (tq - s.t[j - 1]) / (s.t[j] - s.t[j - 1]);
        return (1.0 - w) * s.front[j - 1] + w * s.front[j];
    };
    const double t_last = s.t.back();
    for (std::size_t it = 0; it < s.nt() && s.t[it] + opt.interval <= t_last + 1e-12; ++it) {
        out.t.push_back(s.t[it]);
        out.movement.push_back(std::abs(front_at(s.t[it] + opt.interval) - s.front[it]));
    }
    std::size_t k = out.movement.size();
    while (k > 0 && out.movement[k - 1] < opt.distance)
        --k; // NaN compares false: it ends the quiet stretch
    if (k < out.movement.size() && t_last - out.t[k] >= opt.min_quiet - 1e-12) out.duration = out.t[k];
    return out;
}

} // namespace granval
