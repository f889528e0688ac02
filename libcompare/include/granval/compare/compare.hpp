#pragma once
// The comparison itself: align the series, take every metric per experiment frame and overall, collapse
// durations of both (the paper's definition, granval::collapse_duration), and the uncertainty where repeats
// or several resolutions are given. Pure computation; writing scores and the report is done elsewhere.
#include "granval/compare/align.hpp"
#include "granval/compare/uncertainty.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/profile_series.hpp"

#include <optional>
#include <string>
#include <vector>

namespace granval::compare {

/// Metrics at every aligned time (the experiment's frames inside the overlap).
struct TimeMetrics {
    std::vector<double> t;                                ///< s since release
    std::vector<double> rmse_h;                           ///< m, rmse() of the two profiles
    std::vector<double> nrmse_h;                          ///< -, rmse_h / H0
    std::vector<double> area_error;                       ///< m^2, area_difference()
    std::vector<double> area_error_rel;                   ///< -, area_error / A0
    std::vector<double> one_minus_iou;                    ///< -, one_minus_iou()
    std::vector<double> hausdorff;                        ///< m, hausdorff() of the two surface curves
    std::vector<double> runout_exp, runout_sim;           ///< m, front position past the gate
    std::vector<double> runout_error;                     ///< m, runout_sim - runout_exp
    std::vector<double> gate_height_exp, gate_height_sim; ///< m, h at the gate (x' = 0)
    std::vector<double> max_height_exp, max_height_sim;   ///< m, highest point of each profile
};
TimeMetrics time_metrics(const Aligned& aligned);

/// One scalar score: a value with its unit, its definition and the fraction of its samples that were
/// finite in both series (1: every sample counted; below validation.min_coverage it is not judged).
struct Scalar {
    std::string key;
    double value = 0.0;
    std::string unit;
    std::string doc;
    double coverage = 1.0;
};

/// Fraction of the aligned (t, x) samples of h finite in both series, and of the aligned frames whose
/// fronts are finite in both.
struct Coverage {
    double samples = 0.0;
    double fronts = 0.0;
};
Coverage coverage(const Aligned& aligned);

/// The overall scores (definitions in docs/compare.md; keys of the judged ones are tolerance keys minus
/// "_max").
std::vector<Scalar> scalar_metrics(const Aligned& aligned, const TimeMetrics& per_time,
                                   const CollapseDuration& exp, const CollapseDuration& sim);

struct CompareOptions {
    AlignOptions align;
    CollapseDurationOptions collapse;
    /// End of motion by the front; distance <= 0: one camera pixel (front_stop_pixel of the experiment).
    FrontStopOptions front_stop;
};

/// One camera pixel of the experiment, m: its provenance pixel_size_m (granval extract writes it), else the
/// spacing of its x grid. The default distance of the front-based end of motion.
double front_stop_pixel(const ProfileSeries& experiment);

struct Comparison {
    Aligned aligned;
    TimeMetrics per_time;
    std::vector<Scalar> scalars;
    CollapseDuration duration_exp, duration_sim;
    [[nodiscard]] const Scalar* find(std::string_view key) const;
    /// Value of a scalar that must exist (internal error otherwise).
    [[nodiscard]] double value(std::string_view key) const;
};

Comparison compare_series(const ProfileSeries& experiment, const ProfileSeries& simulation,
                          const CompareOptions& options, const std::string& exp_name,
                          const std::string& sim_name);

// ---- Uncertainty
// ---------------------------------------------------------------------------------------------

/// A simulation at another resolution (particle spacing dx, m).
struct Resolution {
    std::string name;
    ProfileSeries series;
    double dx = 0.0;
};

struct UncertaintyInputs {
    std::vector<std::pair<std::string, ProfileSeries>> repeats; ///< further runs of the same experiment
    std::vector<Resolution> resolutions;                        ///< the same case at other spacings (1 or 2)
    double dx = 0.0;            ///< m, spacing of the main simulation (needed with resolutions)
    double assumed_order = 1.0; ///< p for the two-grid GCI
    double u_input_rel = 0.0;   ///< relative standard uncertainty of S from the model inputs (V&V 20 u_input)
};

struct MetricGci {
    std::string key;            ///< the scalar it is the GCI of
    std::vector<double> dx;     ///< m, fine to coarse
    std::vector<double> values; ///< the scalar on each grid, fine to coarse
    GciResult gci;
};

struct QuantityVv20 {
    std::string key; ///< final_runout, final_height, collapse_duration
    std::string unit;
    Spread experiment; ///< over the primary experiment and its repeats
    Vv20 result;
};

struct Uncertainty {
    std::size_t experiments = 1; ///< primary + repeats
    std::vector<double> h_exp_lo,
        h_exp_hi; ///< m, [nt * nx] envelope of the repeats on the aligned grid (empty: none)
    /// Metrics of every repeat against the primary experiment: the experimental noise floor of each score.
    std::vector<std::pair<std::string, std::vector<Scalar>>> repeat_scores;
    std::vector<MetricGci> gci;
    std::vector<QuantityVv20> vv20;
};

/// Uncertainty of the comparison `main` of `experiment` and the main simulation. Throws granval::Error naming
/// the file when a repeat or resolution does not align.
Uncertainty assess_uncertainty(const Comparison& main, const ProfileSeries& experiment,
                               const ProfileSeries& simulation, const UncertaintyInputs& inputs,
                               const CompareOptions& options);

} // namespace granval::compare
