#pragma once
// QA overlay video: each frame with the detected surface (green), the front (red), the gate position (blue
// tick) and the frame/time, with the release frame marked, so a person checks an extraction at a glance.
// MJPEG in AVI for .avi (OpenCV's own encoder, quality 75), MPEG-4 part 2 (mp4v) otherwise. Frames wider than
// max_width are scaled down.
#include "granval/vision/rectifier.hpp"

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace granval::vision {

class OverlayWriter {
public:
    OverlayWriter(const std::filesystem::path& path, double fps, cv::Size frame, int max_width = 1280);
    /// Draws on a copy of `frame`. columns/rows: rectified grid positions of the surface samples (NaN rows
    /// are skipped); front_col: rectified column of the front (NaN: none).
    void write(const cv::Mat& frame, const Rectifier& grid, const std::vector<int>& columns,
               const std::vector<double>& rows, double front_col, double gate_col, const std::string& label,
               bool release_marker);
    void close();

private:
    std::filesystem::path path_;
    cv::VideoWriter writer_;
    double scale_ = 1.0;
    cv::Size out_size_;
    cv::Mat out_; // reused frame buffer
};

} // namespace granval::vision
