#pragma once
// Frames of a clip, one at a time (never the whole clip in memory): MP4/H.264, AVI/MJPEG and anything else
// OpenCV's FFmpeg backend decodes, or a folder of numbered images. Frame times come from the frame rate
// (t = index / fps). A file that ends before its header's frame count is reported as truncated, with the
// last good frame, so the caller keeps what it extracted.
#include <condition_variable>
#include <cstdint>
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

class VideoSource {
public:
    /// Opens a video file or an image folder; fps_override > 0 replaces the file's rate (needed for
    /// folders). Throws granval::Error naming the path when it is missing, not decodable, or has no frames.
    explicit VideoSource(const std::filesystem::path& path, double fps_override = 0.0);

    /// Reads the next frame (BGR, 8 bit). False at the end of the clip (or where it is truncated).
    bool read(cv::Mat& frame);

    [[nodiscard]] double fps() const { return fps_; }
    [[nodiscard]] cv::Size frame_size() const { return size_; }
    /// Frames announced by the container (0 when unknown).
    [[nodiscard]] std::int64_t expected_frames() const { return expected_; }
    /// Index of the frame returned by the last successful read (-1 before the first).
    [[nodiscard]] std::int64_t index() const { return index_; }
    [[nodiscard]] double time_of(std::int64_t frame_index) const {
        return static_cast<double>(frame_index) / fps_;
    }
    /// After read() returned false: whether the clip stopped short of its announced length.
    [[nodiscard]] bool truncated() const { return truncated_; }
    /// FourCC of the codec as text ("MJPG", "avc1", "image folder").
    [[nodiscard]] const std::string& codec() const { return codec_; }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    cv::VideoCapture capture_;
    std::vector<std::filesystem::path> images_;
    bool is_folder_ = false;
    double fps_ = 0.0;
    cv::Size size_;
    std::int64_t expected_ = 0;
    std::int64_t index_ = -1;
    bool truncated_ = false;
    bool ended_ = false;
    std::string codec_;
    cv::Mat first_; // the first frame, read at open to check decoding
};

/// Decodes ahead on a thread of its own (up to `depth` frames), so that decoding overlaps the measurement of
/// the previous frames; frame buffers are recycled, so no per-frame allocation of full frames.
class PrefetchingReader {
public:
    PrefetchingReader(VideoSource& source, std::size_t depth = 3);
    PrefetchingReader(const PrefetchingReader&) = delete;
    PrefetchingReader& operator=(const PrefetchingReader&) = delete;
    ~PrefetchingReader();
    /// Next frame and its index; false at the end of the clip. Give the previous frame back with recycle().
    bool next(cv::Mat& frame, std::int64_t& index);
    void recycle(cv::Mat&& frame);

private:
    void run();
    VideoSource& source_;
    std::size_t depth_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::pair<cv::Mat, std::int64_t>> ready_;
    std::vector<cv::Mat> free_;
    bool done_ = false, stop_ = false;
    std::exception_ptr error_;
    std::thread thread_;
};

/// SHA-256 of a file's content (for a folder, of its images in order) and its size, "sha256:HEX (N bytes)":
/// provenance that identifies the footage a result came from.
std::string content_hash(const std::filesystem::path& path);

/// Numbered images of a folder (png, jpg, jpeg, tif, tiff, bmp) in numeric order of the digits in their
/// names.
std::vector<std::filesystem::path> numbered_images(const std::filesystem::path& folder);

} // namespace granval::vision
