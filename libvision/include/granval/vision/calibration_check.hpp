#pragma once
// A picture of a calibration on a clip's first frame (`granval calibrate --check CAL.toml clip`), for a
// person to see at a glance whether CAL.toml fits the footage: the floor line (green, y = 0 across the
// frame), the measured points the map was made from (red crosses: ruler ticks and floor points, or the
// homography's image points), the region analysed (yellow), the gate band (blue, with the flow direction),
// the column region the learned segmentation trains its grains on (magenta: upstream of the gate, below
// tank.column_height), and the masks (red, hatched). Lines in tank coordinates are drawn through the lens
// model, so they bend as the recorded picture does.
#include "granval/vision/calibration.hpp"

#include <filesystem>
#include <opencv2/core.hpp>

namespace granval::vision {

/// The drawing on a copy of `frame` (BGR, the recorded first frame).
cv::Mat draw_calibration(const Calibration& cal, const cv::Mat& frame);

/// Reads the first frame of `video` (a video file or an image folder), draws the calibration on it and
/// writes `png` (atomically: a temporary name, then renamed). Throws granval::Error naming the file.
void write_calibration_check(const Calibration& cal, const std::filesystem::path& video,
                             const std::filesystem::path& png);

} // namespace granval::vision
