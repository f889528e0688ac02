#pragma once
// Collapse duration as Wang et al. 2017 (Phys. Fluids 29, 103307, Sec. III) define it: the collapse is over
// when "the difference of the profiles between consecutive 0.1 s is negligible". Implemented once here, used
// by the solver's diagnostics and by compare; the end of motion by the front alone; and the deposit's edge at
// a given thickness.
#include "granval/core/profile_series.hpp"

#include <vector>

namespace granval {

struct CollapseDurationOptions {
    double interval = 0.1; ///< s, the paper's spacing of consecutive profiles
    /// "Negligible": the area swept between h(t) and h(t + interval), int |dh| dx, below this fraction of the
    /// initial column area H0 * L0 (H0, L0 from the series attributes, else from the first profile).
    double threshold = 0.01;
    /// The quiet stretch must last this long up to the last profile of the series (s): a change that drops
    /// below the threshold just before the series ends says nothing about whether the flow has stopped. With
    /// the default (two intervals) the profile at the duration and two later, disjoint 0.1 s comparisons
    /// are all quiet; otherwise the duration is NaN (not settled within the series).
    double min_quiet = 0.2;
};

struct CollapseDuration {
    double duration;                ///< s since release; NaN when the profile never settles within the series
    std::vector<double> t;          ///< s, times at which the change was evaluated
    std::vector<double> change;     ///< relative area change over the following `interval` at each t
    double reference_area;          ///< m^2, the area the change is relative to
};

/// The first time t after which the relative change over `interval` stays below the threshold until the end
/// of the series, provided the series goes on for at least `min_quiet` after t. Times of the series are used as they are (frame or output resolution); h(t + interval) is
/// interpolated linearly in time. NaN heights are skipped.
CollapseDuration collapse_duration(const ProfileSeries& series, const CollapseDurationOptions& options = {});

/// End of motion by the front: the front has stopped when it moves less than `distance` over every
/// `interval` from then to the end of the series. It sits beside the area-based duration: the area measure
/// sees the whole surface settle, this one the front alone (a deposit whose top creeps while its edge is
/// still, or the reverse, gives different answers).
struct FrontStopOptions {
    double interval = 0.1;  ///< s, as the area-based duration
    double distance = 0.0;  ///< m, largest front movement per interval that counts as stopped (> 0)
    double min_quiet = 0.2; ///< s, the quiet stretch must reach this far before the series ends (as above)
};

struct FrontStop {
    double duration;              ///< s since release; NaN when the front never stops within the series
    std::vector<double> t;        ///< s, times at which the movement was evaluated
    std::vector<double> movement; ///< m, |front(t + interval) - front(t)| (NaN where a front is unknown)
};

/// The first time t after which |front(t + interval) - front(t)| stays below `distance` until the end of the
/// series, provided the series goes on for at least `min_quiet` after t; front(t + interval) is interpolated
/// linearly in time. A NaN front counts as movement (the front is not known to be still).
FrontStop front_stop_duration(const ProfileSeries& series, const FrontStopOptions& options);

/// The deposit's edge at a given thickness: from the gate (gate_x) along flow_direction, the farthest point
/// of profile it where h reaches `thickness`, found through samples with h >= thickness and gaps (runs of
/// thinner samples) of at most `max_gap` (m), located between the last such sample and the next one by linear
/// interpolation of h. NaN when the profile is thinner than `thickness` at the gate. Unlike the contract's
/// front (h about one particle spacing, or a few grains on camera) it can be held at the same physical
/// thickness when resolutions or instruments are compared (docs/validation.md, dry resolution study).
double front_at_thickness(const ProfileSeries& series, std::size_t it, double thickness, double max_gap);

/// Area under profile it (trapezoidal, NaN treated as 0), m^2.
double profile_area(const ProfileSeries& series, std::size_t it);

} // namespace granval
