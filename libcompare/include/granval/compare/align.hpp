#pragma once
// Bringing an experiment and a simulation profile series onto one footing before any metric is taken:
//  1. the gate frame: x' = flow_direction * (x - gate_x), so both flow towards +x' from the gate at x' = 0
//     (a series filmed or modelled the other way round is mirrored);
//  2. time: both series already count from the release (t = 0, the contract); nothing is shifted. A lag that
//     would best align them is fitted on request and reported beside the scores, never applied;
//  3. a common x grid over the overlap of the two series, and the experiment's frame times inside the
//     overlap of the two time ranges; the simulation is interpolated linearly in x and in time.
#include "granval/core/profile_series.hpp"

#include <string>
#include <vector>

namespace granval::compare {

/// Most samples (positions x frames) the aligned grid may hold per series: 5e7 doubles = 400 MB.
inline constexpr double kMaxAlignedSamples = 5e7;

/// The series in the gate frame: x' = flow_direction * (x - gate_x), increasing; gate_x' = 0, flow_direction
/// = +1; front mapped the same way, so front' is the runout. Samples are reversed when flow_direction = -1.
ProfileSeries to_gate_frame(const ProfileSeries& series);

/// Every profile interpolated linearly onto positions xq (NaN outside the series' x range or next to NaN).
ProfileSeries resample_x(const ProfileSeries& series, const std::vector<double>& xq);

/// The profiles and fronts at times tq - shift, interpolated linearly between stored times (NaN outside).
ProfileSeries resample_t(const ProfileSeries& series, const std::vector<double>& tq, double shift = 0.0);

struct AlignOptions {
    double dx = 0.0;        ///< m, common grid spacing; 0: the coarser median spacing of the two series
    double lag_range = 0.0; ///< s, fit a lag in [-lag_range, lag_range]; 0: no fit
    double lag_step = 0.0;  ///< s, search step of the lag fit; 0: the experiment's median frame interval
};

/// The lag that minimises the pooled RMSE of h between exp(t) and sim(t - lag), both already in the gate
/// frame on the same x grid. Positive lag: the experiment runs behind the simulation. Evaluated on the
/// experiment frames that stay inside the simulation's time range for every lag searched; refined by a
/// parabola through the best grid point and its neighbours.
struct LagFit {
    bool fitted = false;
    double range = 0.0;        ///< s, searched interval [-range, range]
    double lag = 0.0;          ///< s
    double rmse_at_lag = 0.0;  ///< m
    double rmse_at_zero = 0.0; ///< m, over the same frames (what the scores use)
};
LagFit fit_lag(const ProfileSeries& exp_on_grid, const ProfileSeries& sim_on_grid, double range, double step);

/// Both series on the common grid and the experiment's frame times.
struct Aligned {
    std::vector<double> x;            ///< m, gate frame, uniform
    std::vector<double> t;            ///< s since release: the experiment frames in the time overlap
    std::vector<double> h_exp, h_sim; ///< m, [nt * nx]
    std::vector<double> runout_exp, runout_sim; ///< m, [nt], front position in the gate frame
    double column_height = 0.0;                 ///< m, H0 used to normalise
    std::string column_height_source;           ///< which attribute H0 came from
    double column_area = 0.0; ///< m^2, A0 = H0 * L0 (or the experiment's first profile area)
    int exp_flow_direction = 1, sim_flow_direction = 1;
    LagFit lag;
    [[nodiscard]] std::size_t nx() const { return x.size(); }
    [[nodiscard]] std::size_t nt() const { return t.size(); }
};

/// Aligns the two series. Throws granval::Error naming exp_name / sim_name when the series do not overlap in
/// x or in time, or when the experiment is not marked "experiment" / the simulation "simulation".
Aligned align(const ProfileSeries& experiment, const ProfileSeries& simulation, const AlignOptions& options,
              const std::string& exp_name, const std::string& sim_name);

/// Median spacing of increasing values (0 for fewer than two).
double median_spacing(const std::vector<double>& v);

} // namespace granval::compare
