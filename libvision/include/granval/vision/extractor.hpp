#pragma once
// `granval extract`: footage to a profile series (docs/formats.md). Streams the clip frame by frame: the
// first background_frames form the background model, every frame is rectified, segmented, its surface
// located per column and filtered in time; the release is detected from the change at the gate (or given),
// and times are shifted so that t = 0 is the release (attribute t0 = release in video time).
// Memory: the frames held are the background frames and the temporal window; the result grows by
// 2 * nx doubles per kept frame (use output.dx and `every` for very long clips).
#include "granval/core/profile_series.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/front_release.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace granval::vision {

struct ExtractOptions {
    std::filesystem::path video;
    std::optional<std::filesystem::path> overlay; ///< QA video (MPEG-4 part 2 in .avi or .mp4)
    int overlay_width = 960; ///< px: overlay frames wider than this are drawn scaled down to it
    int overlay_every = 1;   ///< draw every n-th frame into the overlay (and the release frame)
    int every = 1;           ///< keep every n-th frame in the result
    /// s, release in video time (any sign: negative is before the first frame); unset: release.t0 when the
    /// calibration gives it, else detected. detect_t0 forces the detection ("--t0 auto").
    std::optional<double> t0;
    bool detect_t0 = false;
    /// Any skipped frame, gap in the frame grid or truncation is an error (the default skips and counts).
    bool strict = false;
    std::function<void(const std::string&)> warn = [](const std::string&) {};
};

struct ExtractResult {
    ProfileSeries series;
    std::int64_t frames_read = 0;    ///< good frames measured
    std::int64_t frames_skipped = 0; ///< undecodable or of another size
    std::int64_t gaps = 0;           ///< steps of more than 1.5 frame periods in the frame grid
    std::int64_t frames_missing = 0; ///< frame periods inside those gaps
    std::int64_t last_frame = 0;     ///< position of the last frame on the frame grid (t = last / fps)
    bool truncated = false;
    bool release_detected = false;
    bool release_before_clip = false; ///< the pile had left the column in the first frame
    double t0_uncertainty = 0.0;      ///< s, of an extrapolated t0
    ReleaseEstimate release;
    std::vector<double>
        change; ///< per frame: fraction of the gate band that changed since the previous frame
    std::vector<double> escaped; ///< learned segmentation, per frame: LearnedSegmentation::escaped()
    double pixel_size = 0.0;     ///< m per rectified pixel
    double seconds = 0.0;        ///< wall time of the extraction
};

ExtractResult extract_profiles(const Calibration& cal, const ExtractOptions& options);

} // namespace granval::vision
