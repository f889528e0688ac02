#pragma once
// The flow front and the release instant.
// Front: the farthest point, in the flow direction, of the pile connected to its summit where it is higher
// than min_height; linearly interpolated between the last sample above and the first at or below. Unknown
// samples (NaN, e.g. behind the gate) neither extend nor end the pile: the front stays at the last known one.
// A single low sample with the pile going on after it (a dropout) does not end the pile either, nor does a
// run of low samples shorter than max_gap (m; gaps between beads near a one-bead-thick front).
// Release: the fraction of a band around the gate that changed since the previous frame by more than five
// noise deviations of that frame (the gate lifting, then the grains leaving the column; noise and compression
// artefacts stay below). It is still before the release; the release is the first frame whose change exceeds
// the baseline (median) + max(sigma * deviation (MAD), min_change) in two consecutive frames, and the instant
// is interpolated within the frame interval before the first changed frame from the ratio of the first two
// changes (the change per frame is proportional to the time the gate moved in that frame).
#include "granval/vision/calibration.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace granval::vision {

/// Front position (m) of one profile; NaN where no sample exceeds min_height.
double front_position(const std::vector<double>& x, const double* h, double min_height, int flow_direction,
                      double max_gap = 0.0);

struct ReleaseEstimate {
    double t0 = 0.0;                 ///< s, video time
    std::int64_t first_changed = -1; ///< frame index of the first frame after the release
    double baseline = 0.0, threshold = 0.0;
};

struct ReleaseExtrapolation {
    double t0 = 0.0;          ///< s, video time (before frame 0 when the clip starts after the release)
    double uncertainty = 0.0; ///< s: half the spread of the two motion models, plus half a frame
    int frames = 0;           ///< early frames used
};

/// Release of a clip that starts after it, from the runout r (m, front past the gate) of its first frames
/// (frame k at k / fps): the runout is extrapolated back to 0 by a straight line (constant speed) and by
/// r ~ (t - t0)^2 (constant acceleration from rest); t0 is their mean. nullopt when the runout does not grow.
std::optional<ReleaseExtrapolation> extrapolate_release(const std::vector<double>& runout, double fps);

/// Release from the grains leaving the column (learned segmentation): the first frame k >= 1 whose escaped
/// fraction (LearnedSegmentation::escaped) exceeds `threshold` in it and the next frame; t0 is interpolated
/// in the interval before it from the ratio of the fractions of frames k and k + 1. nullopt when never.
std::optional<ReleaseEstimate> release_from_escape(const std::vector<double>& escaped, double fps,
                                                   double threshold = 0.2);

/// Release from the per-frame change signal (one value per frame, frame k at time k / fps);
/// the first `still_frames` are the baseline. nullopt when the threshold is never crossed.
std::optional<ReleaseEstimate> detect_release(const std::vector<double>& change, int still_frames, double fps,
                                              const ExtractionSettings& settings);

} // namespace granval::vision
