#include "granval/vision/video_source.hpp"

#include "granval/core/error.hpp"
#include "granval/core/hash.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace granval::vision {
namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// The last run of digits in a file name, as a number; -1 where there is none.
long long frame_number(const std::filesystem::path& p) {
    const std::string stem = p.stem().string();
    std::size_t end = stem.find_last_of("0123456789");
    if (end == std::string::npos) return -1;
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1])))
        --begin;
    return std::stoll(stem.substr(begin, end - begin + 1));
}

std::string fourcc_text(double v) {
    const auto code = static_cast<std::uint32_t>(v);
    std::string s;
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((code >> (8 * i)) & 0xff);
        s += (c >= 32 && c < 127) ? c : '?';
    }
    return s;
}

} // namespace

std::vector<std::filesystem::path> numbered_images(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> out;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        if (!entry.is_regular_file()) continue;
        const std::string ext = lower(entry.path().extension().string());
        if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" ||
            ext == ".bmp")
            out.push_back(entry.path());
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
        const long long na = frame_number(a), nb = frame_number(b);
        return na != nb ? na < nb : a.filename() < b.filename();
    });
    return out;
}

VideoSource::VideoSource(const std::filesystem::path& path, double fps_override) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw Error("video '" + path.string() + "' does not exist");
    if (std::filesystem::is_directory(path, ec)) {
        is_folder_ = true;
        codec_ = "image folder";
        images_ = numbered_images(path);
        if (images_.empty())
            throw Error("image folder '" + path.string() + "' holds no numbered images (png, jpg, tif, bmp)");
        if (!(fps_override > 0))
            throw Error("image folder '" + path.string() +
                        "' has no frame rate; set video.fps in the calibration file (e.g. 500)");
        fps_ = fps_override;
        expected_ = static_cast<std::int64_t>(images_.size());
        first_ = cv::imread(images_.front().string(), cv::IMREAD_COLOR);
        if (first_.empty())
            throw Error("image '" + images_.front().string() + "' (frame 0) cannot be decoded");
    } else {
        {
            std::ifstream probe(path, std::ios::binary);
            if (!probe) throw Error("video '" + path.string() + "' cannot be read (no permission?)");
        }
        // FFmpeg only: the other backends (GStreamer) print their own assertions on a file they cannot read.
        if (!capture_.open(path.string(), cv::CAP_FFMPEG))
            throw Error("video '" + path.string() +
                        "' cannot be opened: not a container/codec OpenCV's FFmpeg backend decodes "
                        "(expected MP4/H.264, AVI/MJPEG or an image folder)");
        codec_ = fourcc_text(capture_.get(cv::CAP_PROP_FOURCC));
        expected_ = static_cast<std::int64_t>(std::max(0.0, capture_.get(cv::CAP_PROP_FRAME_COUNT)));
        fps_ = fps_override > 0 ? fps_override : capture_.get(cv::CAP_PROP_FPS);
        if (!capture_.read(first_) || first_.empty())
            throw Error("video '" + path.string() + "' (codec '" + codec_ +
                        "'): frame 0 cannot be decoded; unknown codec or a damaged file");
        if (!(fps_ > 0 && std::isfinite(fps_)))
            throw Error("video '" + path.string() +
                        "' announces no frame rate; set video.fps in the calibration file");
    }
    if (first_.channels() == 1) cv::cvtColor(first_, first_, cv::COLOR_GRAY2BGR);
    size_ = first_.size();
}

bool VideoSource::read(cv::Mat& frame) {
    if (ended_) return false;
    const std::int64_t next = index_ + 1;
    bool ok = false;
    if (next == 0) {
        frame = first_;
        first_ = cv::Mat();
        ok = true;
    } else if (is_folder_) {
        if (next < static_cast<std::int64_t>(images_.size())) {
            frame = cv::imread(images_[static_cast<std::size_t>(next)].string(), cv::IMREAD_COLOR);
            ok = !frame.empty();
        }
    } else {
        ok = capture_.read(frame) && !frame.empty();
    }
    if (ok && frame.size() != size_) ok = false;
    if (!ok) {
        ended_ = true;
        // Containers estimate their length from duration * rate: allow one frame of slack.
        truncated_ = expected_ > 0 && next < expected_ - 1;
        return false;
    }
    index_ = next;
    return true;
}

PrefetchingReader::PrefetchingReader(VideoSource& source, std::size_t depth)
    : source_(source), depth_(std::max<std::size_t>(1, depth)), thread_([this] { run(); }) {}

PrefetchingReader::~PrefetchingReader() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

void PrefetchingReader::run() {
    try {
        for (;;) {
            cv::Mat buffer;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                changed_.wait(lock, [&] { return stop_ || ready_.size() < depth_; });
                if (stop_) break;
                if (!free_.empty()) {
                    buffer = std::move(free_.back());
                    free_.pop_back();
                }
            }
            const bool ok = source_.read(buffer); // decodes into the recycled buffer when sizes match
            std::lock_guard<std::mutex> lock(mutex_);
            if (!ok) break;
            ready_.emplace_back(std::move(buffer), source_.index());
            changed_.notify_all();
        }
    } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    changed_.notify_all();
}

bool PrefetchingReader::next(cv::Mat& frame, std::int64_t& index) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !ready_.empty() || done_; });
    if (ready_.empty()) {
        if (error_) std::rethrow_exception(error_);
        return false;
    }
    frame = std::move(ready_.front().first);
    index = ready_.front().second;
    ready_.pop_front();
    changed_.notify_all();
    return true;
}

void PrefetchingReader::recycle(cv::Mat&& frame) {
    if (frame.empty()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.size() < depth_ + 1) free_.push_back(std::move(frame));
}

std::string content_hash(const std::filesystem::path& path) {
    const std::vector<std::filesystem::path> files =
        std::filesystem::is_directory(path) ? numbered_images(path) : std::vector<std::filesystem::path>{path};
    std::uintmax_t bytes = 0;
    for (const auto& f : files)
        bytes += std::filesystem::file_size(f);
    return "sha256:" + sha256_files(files) + " (" + std::to_string(bytes) + " bytes)";
}

} // namespace granval::vision
