#include "granval/vision/overlay_writer.hpp"

#include "granval/core/error.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace granval::vision {

OverlayWriter::OverlayWriter(const std::filesystem::path& path, double fps, cv::Size frame, int max_width)
    : path_(path) {
    // Scaled down by the smallest whole factor that fits max_width: OpenCV's area average over whole
    // blocks is several times faster than at a fractional factor, which cost more than the encoding saved.
    factor_ = std::max(1, (frame.width + max_width - 1) / max_width);
    out_size_ = cv::Size((frame.width / factor_) & ~1, (frame.height / factor_) & ~1);
    // MPEG-4 part 2 (FFmpeg's mpeg4 encoder) in either container: encoding was most of the overlay's cost;
    // with MJPEG (FFmpeg's or OpenCV's encoder) the overlay cost 2.0-2.4x the plain extraction against 1.9x
    // with this one, at the clip's size and on the extraction's thread (docs/benchmarks.md, "The QA overlay").
    const bool avi = path.extension() == ".avi";
    const int fourcc =
        avi ? cv::VideoWriter::fourcc('F', 'M', 'P', '4') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    if (!writer_.open(path.string(), cv::CAP_FFMPEG, fourcc, fps, out_size_, true))
        throw Error("overlay video '" + path.string() +
                    "' cannot be written (folder missing or codec unavailable)");
    thread_ = std::thread([this] { run(); });
}

OverlayWriter::~OverlayWriter() {
    close();
}

void OverlayWriter::run() {
    for (;;) {
        cv::Mat f;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return closing_ || !queue_.empty(); });
            if (queue_.empty()) return; // closing, all encoded
            f = std::move(queue_.front());
            queue_.pop_front();
        }
        changed_.notify_all();
        writer_.write(f);
        std::lock_guard lock(mutex_);
        free_.push_back(std::move(f));
    }
}

void OverlayWriter::write(const cv::Mat& frame, const Rectifier& grid, const std::vector<int>& columns,
                          const std::vector<double>& rows, double front_col, double gate_col,
                          const std::string& label, bool release_marker) {
    cv::Mat out;
    {
        // At most two frames wait for the encoder: a slow encoder holds the extraction back rather than
        // filling the memory.
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return queue_.size() < 2; });
        if (!free_.empty()) {
            out = std::move(free_.back());
            free_.pop_back();
        }
    }
    // The block of the frame that the whole factor covers (at most factor + 1 px are cut at the edges).
    const cv::Mat covered = frame(cv::Rect(0, 0, out_size_.width * factor_, out_size_.height * factor_));
    if (factor_ == 1)
        covered.copyTo(out);
    else
        cv::resize(covered, out, out_size_, 0, 0, cv::INTER_AREA);
    const double sx = 1.0 / factor_, sy = 1.0 / factor_;
    auto to_out = [&](double col, double row) {
        const cv::Point2d p = grid.to_recorded(col, row);
        return cv::Point(static_cast<int>(std::lround(p.x * sx)), static_cast<int>(std::lround(p.y * sy)));
    };
    std::vector<cv::Point> line;
    auto flush = [&] {
        if (line.size() > 1) cv::polylines(out, line, false, {0, 255, 0}, 1, cv::LINE_AA);
        line.clear();
    };
    for (std::size_t c = 0; c < columns.size(); ++c) {
        if (!std::isfinite(rows[c])) {
            flush();
            continue;
        }
        line.push_back(to_out(columns[c], rows[c]));
    }
    flush();
    const double floor_row = grid.rows() - 1;
    cv::line(out, to_out(gate_col, floor_row), to_out(gate_col, floor_row + 8 / sy), {255, 128, 0}, 2);
    if (std::isfinite(front_col))
        cv::line(out, to_out(front_col, floor_row + 6 / sy), to_out(front_col, floor_row - 40 / sy),
                 {0, 0, 255}, 2, cv::LINE_AA);
    const cv::Scalar colour = release_marker ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 255, 255);
    cv::putText(out, label, {8, out_size_.height - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 3,
                cv::LINE_AA);
    cv::putText(out, label, {8, out_size_.height - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                cv::LINE_AA);
    if (release_marker)
        cv::rectangle(out, {0, 0}, {out_size_.width - 1, out_size_.height - 1}, {0, 0, 255}, 4);
    {
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(out));
    }
    changed_.notify_all();
}

void OverlayWriter::close() {
    {
        std::lock_guard lock(mutex_);
        closing_ = true;
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
    writer_.release();
}

} // namespace granval::vision
