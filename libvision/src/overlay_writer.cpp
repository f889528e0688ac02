#include "granval/vision/overlay_writer.hpp"

#include "granval/core/error.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace granval::vision {

OverlayWriter::OverlayWriter(const std::filesystem::path& path, double fps, cv::Size frame, int max_width)
    : path_(path) {
    scale_ = frame.width > max_width ? static_cast<double>(max_width) / frame.width : 1.0;
    out_size_ = cv::Size(static_cast<int>(std::lround(frame.width * scale_)) & ~1,
                         static_cast<int>(std::lround(frame.height * scale_)) & ~1);
    // MPEG-4 part 2 (FFmpeg's mpeg4 encoder) in either container: encoding was most of the overlay's cost,
    // and MJPEG (FFmpeg's or OpenCV's encoder) took three times as long per frame as this one
    // (docs/benchmarks.md, "libvision").
    const bool avi = path.extension() == ".avi";
    const int fourcc =
        avi ? cv::VideoWriter::fourcc('F', 'M', 'P', '4') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    if (!writer_.open(path.string(), cv::CAP_FFMPEG, fourcc, fps, out_size_, true))
        throw Error("overlay video '" + path.string() +
                    "' cannot be written (folder missing or codec unavailable)");
}

void OverlayWriter::write(const cv::Mat& frame, const Rectifier& grid, const std::vector<int>& columns,
                          const std::vector<double>& rows, double front_col, double gate_col,
                          const std::string& label, bool release_marker) {
    if (out_size_ == frame.size())
        frame.copyTo(out_);
    else
        cv::resize(frame, out_, out_size_, 0, 0, cv::INTER_AREA);
    cv::Mat& out = out_;
    const double sx = static_cast<double>(out_size_.width) / frame.cols;
    const double sy = static_cast<double>(out_size_.height) / frame.rows;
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
    writer_.write(out);
}

void OverlayWriter::close() {
    writer_.release();
}

} // namespace granval::vision
