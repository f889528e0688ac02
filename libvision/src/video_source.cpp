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

std::string fourcc_text(double v) {
    const auto code = static_cast<std::uint32_t>(v);
    std::string s;
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((code >> (8 * i)) & 0xff);
        s += (c >= 32 && c < 127) ? c : '?';
    }
    return s;
}

std::string size_text(cv::Size s) {
    return std::to_string(s.width) + " x " + std::to_string(s.height);
}

constexpr std::size_t max_notes = 20;

} // namespace

long long frame_number(const std::filesystem::path& p) {
    const std::string stem = p.stem().string();
    std::size_t end = stem.find_last_of("0123456789");
    if (end == std::string::npos) return -1;
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1])))
        --begin;
    if (end - begin + 1 > 15) return -1; // not a frame number (a hash or a date run into one)
    return std::stoll(stem.substr(begin, end - begin + 1));
}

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
        for (const auto& image : images_) {
            numbers_.push_back(frame_number(image));
            if (numbers_.back() < 0)
                throw Error(
                    "image '" + image.string() +
                    "' has no frame number in its name; expected numbered frames (e.g. frame_0001.png) "
                    "only in image folder '" +
                    path.string() + "'");
            if (numbers_.size() > 1 && numbers_.back() == numbers_[numbers_.size() - 2])
                throw Error("image folder '" + path.string() + "': images '" +
                            images_[numbers_.size() - 2].filename().string() + "' and '" +
                            image.filename().string() + "' have the same frame number " +
                            std::to_string(numbers_.back()) + "; expected one image per frame number");
        }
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
        container_fps_ = capture_.get(cv::CAP_PROP_FPS);
        fps_ = fps_override > 0 ? fps_override : container_fps_;
        if (!capture_.read(first_) || first_.empty())
            throw Error("video '" + path.string() + "' (codec '" + codec_ +
                        "'): frame 0 cannot be decoded; unknown codec or a damaged file");
        decoded_ = 1;
        first_msec_ = last_msec_ = capture_.get(cv::CAP_PROP_POS_MSEC);
        // Timestamps are used from the second frame on, if they increase there.
        use_timestamps_ = container_fps_ > 0 && std::isfinite(container_fps_) && std::isfinite(first_msec_);
        if (!(fps_ > 0 && std::isfinite(fps_)))
            throw Error("video '" + path.string() +
                        "' announces no frame rate; set video.fps in the calibration file");
    }
    if (first_.channels() == 1) cv::cvtColor(first_, first_, cv::COLOR_GRAY2BGR);
    size_ = first_.size();
}

void VideoSource::problem(const std::string& what, bool skipped_frame, std::int64_t missing) {
    if (skipped_frame)
        ++counts_.skipped;
    else
        ++counts_.gaps, counts_.missing += missing;
    const std::string where = (is_folder_ ? "image folder '" : "video '") + path_.string() + "': ";
    if (strict_)
        throw Error(where + what +
                    "; --strict refuses skipped frames and gaps (run without it to skip and "
                    "count them)");
    if (notes_.size() < max_notes) notes_.push_back(where + what);
}

// The next decodable video frame and its position; false at the end of the stream.
bool VideoSource::read_video(cv::Mat& frame, std::int64_t& position) {
    // A failed read before the announced length may be one damaged frame: try on, up to a few frames.
    // Failures are counted as skipped frames only when a frame decodes after them (else: the end, or a
    // truncation).
    int failures = 0;
    for (;;) {
        if (capture_.read(frame) && !frame.empty()) break;
        ++decoded_;
        ++failures;
        if (failures > 8 || !(expected_ > 0 && decoded_ < expected_ - 1)) return false;
    }
    for (int k = 1; k <= failures; ++k)
        problem("frame " + std::to_string(index_ + k) + " cannot be decoded (skipped)", true);
    ++decoded_;
    position = index_ + 1 + (failures > 0 ? failures : 0);
    const double msec = capture_.get(cv::CAP_PROP_POS_MSEC);
    if (use_timestamps_ && counts_.read == 1 && !(msec > last_msec_)) use_timestamps_ = false; // none given
    if (use_timestamps_ && std::isfinite(msec) && msec > last_msec_) {
        const double periods = (msec - last_msec_) * 1e-3 * container_fps_;
        const auto at = static_cast<std::int64_t>(std::llround((msec - first_msec_) * 1e-3 * container_fps_));
        position = std::max(index_ + 1, at);
        if (periods > 1.5 && failures == 0) {
            std::ostringstream m;
            m << "a gap of " << periods << " frame periods before frame " << position << " (timestamp "
              << msec * 1e-3 << " s, the previous frame at " << last_msec_ * 1e-3 << " s)";
            problem(m.str(), false, std::max<std::int64_t>(0, position - index_ - 1));
        }
        last_msec_ = msec;
    }
    return true;
}

bool VideoSource::read(cv::Mat& frame) {
    if (ended_) return false;
    for (;;) {
        std::int64_t position = index_ + 1;
        bool ok = false;
        std::string name; // the frame, for messages
        if (index_ < 0) {
            frame = first_;
            first_ = cv::Mat();
            position = 0;
            ok = true;
        } else if (is_folder_) {
            if (next_image_ < images_.size()) {
                const std::size_t i = next_image_++;
                position = numbers_[i] - numbers_.front();
                name =
                    "image '" + images_[i].filename().string() + "' (frame " + std::to_string(position) + ")";
                const long long step = numbers_[i] - numbers_[i - 1];
                if (step > 1)
                    problem(std::to_string(step - 1) + " frame(s) missing before " + name + " (numbers " +
                                std::to_string(numbers_[i - 1]) + " to " + std::to_string(numbers_[i]) + ")",
                            false, step - 1);
                frame = cv::imread(images_[i].string(), cv::IMREAD_COLOR);
                if (frame.empty()) {
                    problem(name + " cannot be decoded (skipped)", true);
                    continue;
                }
                ok = true;
            }
        } else {
            ok = read_video(frame, position);
            name = "frame " + std::to_string(position);
        }
        if (!ok) {
            ended_ = true;
            // Containers estimate their length from duration * rate: allow one frame of slack.
            // The frame slots covered (index_ + 1) count the gaps too, not the failed reads at the end.
            truncated_ = !is_folder_ && expected_ > 0 && index_ + 1 < expected_ - 1;
            if (truncated_ && strict_)
                throw Error("video '" + path_.string() + "' is truncated: the container announces " +
                            std::to_string(expected_) + " frames but the stream ends after frame " +
                            std::to_string(index_) + "; --strict refuses a clip that ends early");
            return false;
        }
        if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
        if (frame.size() != size_) {
            problem(name + " is " + size_text(frame.size()) + " px, the clip's first frame " +
                        size_text(size_) + " px (skipped)",
                    true);
            index_ = std::max(index_, position); // its slot on the frame grid is taken
            continue;
        }
        index_ = position;
        ++counts_.read;
        return true;
    }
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
    const std::vector<std::filesystem::path> files = std::filesystem::is_directory(path)
                                                         ? numbered_images(path)
                                                         : std::vector<std::filesystem::path>{path};
    std::uintmax_t bytes = 0;
    for (const auto& f : files)
        bytes += std::filesystem::file_size(f);
    return "sha256:" + sha256_files(files) + " (" + std::to_string(bytes) + " bytes)";
}

} // namespace granval::vision
