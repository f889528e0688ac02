#include "granval/core/validation_keys.hpp"

#include "granval/core/collapse.hpp"

#include <limits>

namespace granval::config {

const std::vector<JudgedMetric>& judged_metric_definitions() {
    // Tolerance doc text; the metric definitions are in libcompare (compare.cpp) and docs/compare.md.
    static const std::vector<JudgedMetric> metrics = {
        {"nrmse_h", "largest accepted NRMSE of h (RMSE / H0) over all aligned frames"},
        {"area_error", "largest accepted time-mean L1 area error / A0"},
        {"one_minus_iou", "largest accepted time-mean 1 - IoU of the areas under the profiles"},
        {"hausdorff", "largest accepted Hausdorff distance between the surface curves / H0, over all frames"},
        {"runout_error",
         "largest accepted magnitude of the final runout error, relative to the experiment's final runout"},
        {"final_height_error",
         "largest accepted magnitude of the final height error, relative to the experiment's final height"},
        {"collapse_duration_error",
         "largest accepted magnitude of the collapse duration error, relative to the experiment's"},
    };
    return metrics;
}

void add_validation_keys(Schema& schema, bool tolerances_required) {
    for (const JudgedMetric& j : judged_metric_definitions()) {
        KeySpec spec{
            .key = "validation." + j.key + "_max", .kind = Kind::Real, .unit = "-", .doc = j.doc, .min = 0.0};
        if (!tolerances_required) {
            spec.default_value = std::numeric_limits<double>::quiet_NaN();
            spec.doc += " (required by compare and validate; nan = not judged)";
        }
        schema.add(std::move(spec));
    }
    schema.add({.key = "validation.lag_range",
                .kind = Kind::Real,
                .unit = "s",
                .doc = "fit a time lag in [-lag_range, lag_range] and report it beside the scores (never "
                       "applied); 0: no fit",
                .default_value = 0.1,
                .min = 0.0,
                .max = 10.0});
    schema.add(
        {.key = "validation.duration_threshold",
         .kind = Kind::Real,
         .unit = "-",
         .doc =
             "the collapse is over when the area swept by the profile in 0.1 s stays below this fraction of "
             "H0 L0 (Wang et al. 2017's \"negligible\"); the same for both series",
         .default_value = CollapseDurationOptions{}.threshold,
         .min = 0.0,
         .max = 1.0,
         .min_exclusive = true});
    schema.add({.key = "validation.front_stop_distance",
                .kind = Kind::Real,
                .unit = "m",
                .doc = "the front has stopped when it moves less than this in 0.1 s (beside the area-based "
                       "duration); nan: one camera pixel, the experiment's pixel_size_m, else its x spacing",
                .default_value = std::numeric_limits<double>::quiet_NaN(),
                .min = 0.0,
                .min_exclusive = true});
    schema.add(
        {.key = "validation.profile_times",
         .kind = Kind::RealList,
         .unit = "s",
         .doc = "times since release of the report's profile overlays; empty: six spread over the overlap",
         .default_value = std::vector<double>{},
         .min = 0.0});
    schema.add(
        {.key = "validation.min_coverage",
         .kind = Kind::Real,
         .unit = "-",
         .doc =
             "smallest fraction of a judged score's samples finite in both series (each score's coverage); "
             "below it the verdict is \"insufficient data\"",
         .default_value = 0.8,
         .min = 0.0,
         .max = 1.0});
    schema.add({.key = "validation.note",
                .kind = Kind::String,
                .unit = "",
                .doc = "one sentence the report prints under its verdict: what these tolerances judge (e.g. "
                       "that the footage is a render of the model itself); empty: none",
                .default_value = std::string{}});
    schema.add({.key = "validation.u_input",
                .kind = Kind::Real,
                .unit = "-",
                .doc = "relative standard uncertainty of the simulated quantities due to the model inputs "
                       "(V&V 20 u_input)",
                .default_value = 0.0,
                .min = 0.0});
}

} // namespace granval::config
