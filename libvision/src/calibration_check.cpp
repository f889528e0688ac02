#include "granval/vision/calibration_check.hpp"

#include "granval/core/error.hpp"
#include "granval/vision/video_source.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace granval::vision {
namespace {

// A tank-plane polyline from a to b, sampled finely so that it follows the lens distortion.
std::vector<cv::Point> tank_line(const Calibration& cal, cv::Point2d a, cv::Point2d b) {
    std::vector<cv::Point> out;
    const int n = 64;
    for (int i = 0; i <= n; ++i) {
        const double w = static_cast<double>(i) / n;
        const cv::Point2d p = cal.tank_to_recorded(a * (1 - w) + b * w);
        if (std::isfinite(p.x) && std::isfinite(p.y)) out.emplace_back(cvRound(p.x), cvRound(p.y));
    }
    return out;
}

void tank_box(cv::Mat& img, const Calibration& cal, double x0, double x1, double y0, double y1,
              const cv::Scalar& colour, int thickness) {
    const std::vector<cv::Point2d> corners{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
    for (std::size_t i = 0; i + 1 < corners.size(); ++i)
        cv::polylines(img, tank_line(cal, corners[i], corners[i + 1]), false, colour, thickness, cv::LINE_AA);
}

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour) {
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
}

std::string num(double v) {
    std::ostringstream o;
    o << std::setprecision(4) << v;
    return o.str();
}

cv::Point recorded(const Calibration& cal, cv::Point2d tank) {
    const cv::Point2d p = cal.tank_to_recorded(tank);
    return {cvRound(p.x), cvRound(p.y)};
}

} // namespace

cv::Mat draw_calibration(const Calibration& cal, const cv::Mat& frame) {
    cv::Mat img = frame.clone();
    const cv::Scalar green(0, 220, 0), red(0, 0, 255), yellow(0, 230, 255), blue(255, 140, 0),
        magenta(255, 0, 255);
    // Masks: hatched red rectangles.
    for (const cv::Rect& m : cal.masks) {
        cv::rectangle(img, m, red, 1);
        for (int k = -m.height; k < m.width; k += 6)
            cv::line(img, {m.x + std::max(0, k), m.y + std::max(0, -k)},
                     {m.x + std::min(m.width, k + m.height), m.y + std::min(m.height, m.width - k)}, red, 1);
    }
    // The floor line across the frame's width: from the tank x of the frame's left and right edges.
    const double span = cal.x_max - cal.x_min;
    cv::polylines(img, tank_line(cal, {cal.x_min - 0.25 * span, 0.0}, {cal.x_max + 0.25 * span, 0.0}), false,
                  green, 1, cv::LINE_AA);
    tank_box(img, cal, cal.x_min, cal.x_max, 0.0, cal.y_max, yellow, 1);
    // The gate band, and an arrow in the flow direction at mid height.
    const double g0 = cal.gate_x, g1 = cal.gate_x + cal.flow_direction * cal.gate_width;
    tank_box(img, cal, std::min(g0, g1), std::max(g0, g1), 0.0, cal.y_max, blue, 2);
    const double arrow = std::max(0.02, 0.1 * span) * cal.flow_direction;
    cv::arrowedLine(img, recorded(cal, {g1, 0.5 * cal.y_max}), recorded(cal, {g1 + arrow, 0.5 * cal.y_max}),
                    blue, 2, cv::LINE_AA, 0, 0.25);
    // The column region the learned segmentation trains on.
    const double upstream_end = cal.flow_direction > 0 ? cal.x_min : cal.x_max;
    const double top = cal.column_height > 0 ? cal.column_height : 0.5 * cal.y_max;
    tank_box(img, cal, std::min(upstream_end, cal.gate_x), std::max(upstream_end, cal.gate_x), 0.0, top,
             magenta, 1);
    for (const cv::Point2d& p : cal.measured_points)
        cv::drawMarker(img, recorded(cal, cal.to_tank(p)), red, cv::MARKER_CROSS, 12, 2);
    int y = 18;
    const auto line = [&](const std::string& t, const cv::Scalar& c) {
        label(img, t, {8, y}, c);
        y += 18;
    };
    line("floor y = 0", green);
    line("region analysed x " + num(cal.x_min) + " .. " + num(cal.x_max) + " m, y <= " + num(cal.y_max) +
             " m",
         yellow);
    line("gate x = " + num(cal.gate_x) + " m, flow " + (cal.flow_direction > 0 ? "+x" : "-x"), blue);
    line(std::string(cal.column_height > 0 ? "column" : "column (height unknown: lower half)") +
             " region (learned segmentation's grains)",
         magenta);
    line(cal.method + " map points, reprojection RMS " + num(cal.reprojection_rms_px) + " px" +
             (cal.masks.empty() ? "" : "; masks hatched"),
         red);
    return img;
}

void write_calibration_check(const Calibration& cal, const std::filesystem::path& video,
                             const std::filesystem::path& png) {
    VideoSource src(video, cal.fps > 0 ? cal.fps : 1.0);
    cv::Mat frame;
    if (!src.read(frame))
        throw Error("calibrate --check: '" + video.string() + "' has no readable first frame");
    const cv::Mat img = draw_calibration(cal, frame);
    std::filesystem::path tmp = png;
    tmp += ".partial.png";
    if (!cv::imwrite(tmp.string(), img)) {
        std::filesystem::remove(tmp);
        throw Error("calibrate --check: cannot write '" + png.string() + "'");
    }
    std::filesystem::rename(tmp, png);
}

} // namespace granval::vision
