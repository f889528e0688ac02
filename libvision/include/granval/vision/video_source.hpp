#pragma once
// Frames of a clip, one at a time (never the whole clip in memory): MP4/H.264, AVI/MJPEG and anything else
// OpenCV's FFmpeg backend decodes, or a folder of numbered images. Every frame has a position on the clip's
// frame grid, so that t = position / fps:
//   - image folders: the frame number in the file name minus the first one (a missing image leaves a gap in
//     t, not a shift; two files with one number are refused);
//   - video files: the container's timestamp (CAP_PROP_POS_MSEC after each read) in frame periods of the
//     container's rate, where the backend gives increasing timestamps; else the count of frames read.
// A step of more than 1.5 frame periods is a gap (counted). A frame that cannot be decoded, or has another
// size than the first, is skipped and counted, and reading goes on to the end of the clip; the first frame
// must decode. In strict mode any skipped frame, gap or truncation throws instead. A file that ends before
// its header's frame count is reported as truncated, with the last good frame.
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

/// What reading a clip met: frames returned, frames skipped (undecodable or of another size), gaps in the
/// frame grid and the frames missing in them.
struct FrameCounts {
    std::int64_t read = 0, skipped = 0, gaps = 0, missing = 0;
};

class VideoSource {
public:
    /// Opens a video file or an image folder; fps_override > 0 replaces the file's rate (needed for
    /// folders). Throws granval::Error naming the path when it is missing, not decodable, or has no frames.
    explicit VideoSource(const std::filesystem::path& path, double fps_override = 0.0);

    /// Reads the next good frame (BGR, 8 bit), skipping and counting bad ones. False at the end of the clip
    /// (or where it is truncated).
    bool read(cv::Mat& frame);
    /// Strict: a skipped frame, a gap or a truncation throws granval::Error naming the frame.
    void set_strict(bool strict) { strict_ = strict; }
    [[nodiscard]] const FrameCounts& counts() const { return counts_; }
    /// The first problems met (skipped frames, gaps), one line each, at most a few dozen.
    [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }
    /// Whether video frames are placed by the container's timestamps (false: by count; folders: numbers).
    [[nodiscard]] bool timestamps_used() const { return use_timestamps_; }

    [[nodiscard]] double fps() const { return fps_; }
    [[nodiscard]] cv::Size frame_size() const { return size_; }
    /// Frames announced by the container (0 when unknown).
    [[nodiscard]] std::int64_t expected_frames() const { return expected_; }
    /// Position on the frame grid of the frame returned by the last successful read (-1 before the first).
    [[nodiscard]] std::int64_t index() const { return index_; }
    [[nodiscard]] double time_of(std::int64_t frame_index) const {
        return static_cast<double>(frame_index) / fps_;
    }
    /// After read() returned false: whether the clip stopped short of its announced length.
    [[nodiscard]] bool truncated() const { return truncated_; }
    /// Position of the last frame once read() returned false.
    [[nodiscard]] std::int64_t last_index() const { return index_; }
    /// FourCC of the codec as text ("MJPG", "avc1", "image folder").
    [[nodiscard]] const std::string& codec() const { return codec_; }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
    void problem(const std::string& what, bool skipped_frame, std::int64_t missing = 0);
    bool read_video(cv::Mat& frame, std::int64_t& position);
    std::filesystem::path path_;
    cv::VideoCapture capture_;
    std::vector<std::filesystem::path> images_;
    std::vector<long long> numbers_; // frame number of each image
    std::size_t next_image_ = 1;     // image read next (0 is read at open)
    bool use_timestamps_ = false;
    double container_fps_ = 0.0, first_msec_ = 0.0, last_msec_ = 0.0;
    std::int64_t decoded_ = 0; // video frames decoded so far (good or not)
    bool strict_ = false;
    FrameCounts counts_;
    std::vector<std::string> notes_;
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

/// The frame number of an image file: the last run of digits in its name; -1 where there is none.
long long frame_number(const std::filesystem::path& image);

} // namespace granval::vision
