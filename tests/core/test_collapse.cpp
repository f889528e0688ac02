#include "granval/core/collapse.hpp"
#include "granval/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using granval::ProfileSeries;

namespace {
// A column whose height relaxes exponentially towards a deposit with time constant tau.
ProfileSeries relaxing_column(double tau, double t_end, double dt) {
    ProfileSeries s;
    for (int i = 0; i <= 100; ++i) s.x.push_back(0.003 * i);
    for (double t = 0.0; t <= t_end + 1e-12; t += dt) s.t.push_back(t);
    s.column_height = 0.08;
    s.column_length = 0.06;
    for (double t : s.t) {
        const double w = std::exp(-t / tau);
        for (double x : s.x) {
            const double initial = x <= 0.06 ? 0.08 : 0.0;
            const double final_h = std::max(0.0, 0.04 * (1.0 - x / 0.2));
            s.h.push_back(w * initial + (1.0 - w) * final_h);
        }
        s.front.push_back(0.06 + (1.0 - w) * 0.14);
    }
    return s;
}
} // namespace

TEST(CollapseDuration, SettlesWhereTheChangeOverTheIntervalFallsBelowTheThreshold) {
    const double tau = 0.1;
    const ProfileSeries s = relaxing_column(tau, 2.0, 0.002);
    const auto r = granval::collapse_duration(s, {0.1, 0.01});
    ASSERT_TRUE(std::isfinite(r.duration));
    // change(t) = A_diff * exp(-t/tau) * (1 - exp(-0.1/tau)) / A0, solve change = 0.01 analytically.
    double a_diff = 0.0;
    for (std::size_t ix = 1; ix < s.nx(); ++ix) {
        auto d = [&](std::size_t i) {
            const double x = s.x[i];
            return std::abs((x <= 0.06 ? 0.08 : 0.0) - std::max(0.0, 0.04 * (1.0 - x / 0.2)));
        };
        a_diff += 0.5 * (d(ix) + d(ix - 1)) * (s.x[ix] - s.x[ix - 1]);
    }
    const double expected = tau * std::log(a_diff * (1.0 - std::exp(-1.0)) / (0.01 * 0.08 * 0.06));
    EXPECT_NEAR(r.duration, expected, 0.004);
}

TEST(CollapseDuration, SlowerCollapseLastsLonger) {
    const auto fast = granval::collapse_duration(relaxing_column(0.1, 3.0, 0.01));
    const auto slow = granval::collapse_duration(relaxing_column(0.3, 3.0, 0.01));
    EXPECT_GT(slow.duration, 2.0 * fast.duration);
}

TEST(CollapseDuration, NotSettledWithinTheSeriesIsNaN) {
    // A front still advancing at 0.1 m/s at the end of the series: never over.
    ProfileSeries s = relaxing_column(1e9, 1.0, 0.01);
    for (std::size_t it = 0; it < s.nt(); ++it)
        for (std::size_t ix = 0; ix < s.nx(); ++ix) s.h_at(it, ix) = s.x[ix] <= 0.06 + 0.1 * s.t[it] ? 0.05 : 0.0;
    const auto r = granval::collapse_duration(s);
    EXPECT_TRUE(std::isnan(r.duration));
}

TEST(CollapseDuration, StaticColumnIsOverAtOnce) {
    const auto r = granval::collapse_duration(relaxing_column(1e9, 1.0, 0.01));
    EXPECT_DOUBLE_EQ(r.duration, 0.0);
}

namespace {
// A front of height 5 cm advancing at 0.1 m/s until t_stop, at rest after, sampled every 0.01 s to t_end.
ProfileSeries front_stopping_at(double t_stop, double t_end) {
    ProfileSeries s = relaxing_column(1e9, t_end, 0.01);
    for (std::size_t it = 0; it < s.nt(); ++it)
        for (std::size_t ix = 0; ix < s.nx(); ++ix)
            s.h_at(it, ix) = s.x[ix] <= 0.06 + 0.1 * std::min(s.t[it], t_stop) ? 0.05 : 0.0;
    return s;
}
} // namespace

TEST(CollapseDuration, QuietOnlyAtTheEndOfTheSeriesIsNotSettled) {
    // The front stops at 0.5 s: the change over the following 0.1 s drops below 1 % just before 0.5 s.
    const auto long_enough = granval::collapse_duration(front_stopping_at(0.5, 1.0));
    ASSERT_TRUE(std::isfinite(long_enough.duration));
    EXPECT_NEAR(long_enough.duration, 0.49, 0.011);
    // The same flow cut 0.15 s after it stops: only one quiet 0.1 s comparison fits, too short to say it is over.
    const auto cut = granval::collapse_duration(front_stopping_at(0.5, 0.65));
    EXPECT_TRUE(std::isnan(cut.duration)) << cut.duration;
    // Asking for no quiet stretch restores the bare definition.
    granval::CollapseDurationOptions bare;
    bare.min_quiet = 0.0;
    EXPECT_NEAR(granval::collapse_duration(front_stopping_at(0.5, 0.65), bare).duration, 0.49, 0.011);
}

TEST(FrontAtThickness, FindsWhereAWedgeThinsToTheThicknessAndStopsAtLongGaps) {
    // A deposit h = 0.04 (1 - x / 0.2) from a gate at 0.06 m: h reaches 5 mm at x = 0.175 m exactly.
    ProfileSeries s;
    for (int i = 0; i <= 100; ++i)
        s.x.push_back(0.003 * i);
    s.t = {0.0};
    s.gate_x = 0.06;
    for (double x : s.x)
        s.h.push_back(std::max(0.0, 0.04 * (1.0 - x / 0.2)));
    s.front = {0.2};
    EXPECT_NEAR(granval::front_at_thickness(s, 0, 0.005, 0.006), 0.175, 1e-12);
    EXPECT_NEAR(granval::front_at_thickness(s, 0, 0.02, 0.006), 0.1, 1e-12);
    // a patch past a gap of two thin samples (6 mm) is joined with max_gap = 6 mm, not with 5 mm
    ProfileSeries patchy = s;
    for (std::size_t i = 0; i < s.nx(); ++i)
        patchy.h[i] = s.x[i] <= 0.0901 ? 0.01 : (std::abs(s.x[i] - 0.099) < 1e-9 ? 0.01 : 0.0);
    EXPECT_NEAR(granval::front_at_thickness(patchy, 0, 0.005, 0.006), 0.099 + 0.0015, 1e-9);
    EXPECT_NEAR(granval::front_at_thickness(patchy, 0, 0.005, 0.005), 0.090 + 0.0015, 1e-9);
    // flowing towards -x from a gate at 0.24 m: the mirror image
    ProfileSeries mirrored = s;
    mirrored.flow_direction = -1;
    mirrored.gate_x = 0.24;
    for (std::size_t i = 0; i < s.nx(); ++i)
        mirrored.h[i] = s.h[s.nx() - 1 - i];
    EXPECT_NEAR(granval::front_at_thickness(mirrored, 0, 0.005, 0.006), 0.3 - 0.175, 1e-12);
    // thinner than the thickness at the gate: no deposit edge; bad arguments name themselves
    EXPECT_TRUE(std::isnan(granval::front_at_thickness(s, 0, 0.05, 0.006)));
    EXPECT_THROW((void)granval::front_at_thickness(s, 0, 0.0, 0.006), granval::Error);
    EXPECT_THROW((void)granval::front_at_thickness(s, 1, 0.005, 0.006), granval::Error);
}

TEST(FrontStop, TheFrontStopsWhereItsMovementPerIntervalFallsBelowTheDistance) {
    // front(t) = 0.06 + 0.14 (1 - exp(-t/tau)): it moves 0.14 exp(-t/tau) (1 - exp(-0.1/tau)) in 0.1 s.
    const double tau = 0.1, distance = 0.001;
    const ProfileSeries s = relaxing_column(tau, 2.0, 0.002);
    const auto r = granval::front_stop_duration(s, {0.1, distance, 0.2});
    const double expected = tau * std::log(0.14 * (1.0 - std::exp(-1.0)) / distance);
    ASSERT_TRUE(std::isfinite(r.duration));
    EXPECT_NEAR(r.duration, expected, 0.003);
    ASSERT_EQ(r.t.size(), r.movement.size());
    EXPECT_NEAR(r.movement.front(), 0.14 * (1.0 - std::exp(-1.0)), 1e-9);
    // A larger distance counts the front as still earlier; a slower front stops later.
    EXPECT_LT(granval::front_stop_duration(s, {0.1, 4 * distance, 0.2}).duration, r.duration);
    EXPECT_GT(granval::front_stop_duration(relaxing_column(0.3, 4.0, 0.01), {0.1, distance, 0.2}).duration,
              r.duration);
}

TEST(FrontStop, AFrontStillMovingAtTheEndOrUnknownHasNotStopped) {
    ProfileSeries s = relaxing_column(0.1, 2.0, 0.01);
    // Moving steadily to the end: never stops.
    for (std::size_t i = 0; i < s.nt(); ++i)
        s.front[i] = 0.06 + 0.05 * s.t[i];
    EXPECT_TRUE(std::isnan(granval::front_stop_duration(s, {0.1, 0.001, 0.2}).duration));
    // Still, but for less than min_quiet before the series ends: not called stopped.
    for (std::size_t i = 0; i < s.nt(); ++i)
        s.front[i] = 0.06 + 0.05 * std::min(s.t[i], 1.85);
    EXPECT_TRUE(std::isnan(granval::front_stop_duration(s, {0.1, 0.001, 0.2}).duration));
    // It moves 0.05 (1.85 - t) in the 0.1 s after t, below 1 mm from t = 1.83 on (0.01 s samples).
    EXPECT_NEAR(granval::front_stop_duration(s, {0.1, 0.001, 0.05}).duration, 1.835, 0.0051);
    // An unknown front late in the series ends any quiet stretch before it.
    for (std::size_t i = 0; i < s.nt(); ++i)
        s.front[i] = 0.06 + 0.05 * std::min(s.t[i], 0.5);
    s.front[180] = std::nan("");
    const auto r = granval::front_stop_duration(s, {0.1, 0.001, 0.05});
    EXPECT_GT(r.duration, 1.8);
    EXPECT_THROW(granval::front_stop_duration(s, {0.1, 0.0, 0.2}), granval::Error);
}
