#pragma once
// QA overlay video: each frame with the detected surface (green), the front (red), the gate position (blue
// tick) and the frame/time, with the release frame marked, so a person checks an extraction at a glance.
// MPEG-4 part 2 (FFmpeg's mpeg4 encoder) in .avi or .mp4. Frames wider than max_width are drawn scaled down
// by a whole factor (the encoder's cost grows with the pixels); every n-th frame only, by option. The frames
// are encoded on a thread of their own, so drawing and encoding overlap the measurement of the next frame.
#include "granval/vision/rectifier.hpp"

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>
#include <vector>

namespace granval::vision {

class OverlayWriter {
public:
    /// max_width: px; frames wider are drawn scaled down by the smallest whole factor that fits it.
    OverlayWriter(const std::filesystem::path& path, double fps, cv::Size frame, int max_width);
    OverlayWriter(const OverlayWriter&) = delete;
    OverlayWriter& operator=(const OverlayWriter&) = delete;
    ~OverlayWriter();
    /// Draws on a scaled copy of `frame` and queues it for the encoder. columns/rows: rectified grid
    /// positions of the surface samples (NaN rows are skipped); front_col: rectified column of the front
    /// (NaN: none).
    void write(const cv::Mat& frame, const Rectifier& grid, const std::vector<int>& columns,
               const std::vector<double>& rows, double front_col, double gate_col, const std::string& label,
               bool release_marker);
    /// Encodes what is queued and closes the file.
    void close();
    [[nodiscard]] cv::Size size() const { return out_size_; }

private:
    void run();
    std::filesystem::path path_;
    cv::VideoWriter writer_;
    int factor_ = 1; // the frame is drawn scaled down by this whole factor
    cv::Size out_size_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<cv::Mat> queue_; // drawn frames waiting for the encoder
    std::vector<cv::Mat> free_; // encoded frames' buffers, reused
    bool closing_ = false;
    std::thread thread_;
};

} // namespace granval::vision
