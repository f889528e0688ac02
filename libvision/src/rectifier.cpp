#include "granval/vision/rectifier.hpp"

#include "granval/core/error.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace granval::vision {

Rectifier::Rectifier(const Calibration& cal, cv::Size frame) : cal_(&cal) {
    cal.check_against_frame(frame);
    const cv::Matx33d& h = cal.image_to_tank;
    const double a = h(0, 0);
    const double tol = 1e-9 * std::abs(a);
    crop_ = !cal.lens.enabled && std::abs(h(0, 1)) <= tol && std::abs(h(1, 0)) <= tol &&
            std::abs(h(2, 0)) < 1e-12 && std::abs(h(2, 1)) < 1e-12 && a > 0 &&
            std::abs(h(0, 0) + h(1, 1)) <= 1e-6 * a;
    cv::Mat recorded_mask(frame, CV_8U, cv::Scalar(0));
    for (const cv::Rect& r : cal.masks)
        recorded_mask(r & cv::Rect({0, 0}, frame)).setTo(255);
    if (crop_) {
        // x = a u + c, y = -a v + d (h(2,2) == 1 after normalisation)
        const double c = h(0, 2) / h(2, 2), d = h(1, 2) / h(2, 2), s = a / h(2, 2);
        const int u0 = static_cast<int>(std::ceil((cal.x_min - c) / s - 1e-9));
        const int u1 = static_cast<int>(std::floor((cal.x_max - c) / s + 1e-9));
        const int v_floor = static_cast<int>(std::floor(d / s + 1e-9)); // last row with y >= 0
        const int v_top = static_cast<int>(std::ceil((d - cal.y_max) / s - 1e-9));
        roi_ = cv::Rect(u0, v_top, u1 - u0 + 1, v_floor - v_top + 1) & cv::Rect({0, 0}, frame);
        cols_ = roi_.width;
        rows_ = roi_.height;
        dx_ = dy_ = s;
        x0_ = s * roi_.x + c;
        y0_ = d - s * roi_.y;
        mask_ = recorded_mask(roi_).clone();
    } else {
        const double p = cal.pixel_size_at({0.5 * (cal.x_min + cal.x_max), 0.5 * cal.y_max});
        dx_ = dy_ = p;
        // The remap grid is bounded by the frame: the region analysed at its mean pixel size holds at most
        // four times the frame's pixels (else the map is near-singular somewhere).
        const double cells = ((cal.x_max - cal.x_min) / p + 1) * (cal.y_max / p + 1);
        if (!(cells <= 4.0 * frame.area()))
            throw Error(cal.source + ": the region analysed would rectify to " + config::format_real(cells) +
                        " px at the pixel size " + config::format_real(p) +
                        " m of its centre, more than four times the " + std::to_string(frame.width) + " x " +
                        std::to_string(frame.height) + " frame; check the calibration points and roi");
        cols_ = static_cast<int>(std::floor((cal.x_max - cal.x_min) / p)) + 1;
        rows_ = static_cast<int>(std::floor(cal.y_max / p)) + 1;
        x0_ = cal.x_min;
        y0_ = (rows_ - 1) * p;
        cv::Mat mx(rows_, cols_, CV_32F), my(rows_, cols_, CV_32F);
        for (int i = 0; i < rows_; ++i)
            for (int j = 0; j < cols_; ++j) {
                const cv::Point2d q = cal.tank_to_recorded({x_of_col(j), y_of_row(i)});
                mx.at<float>(i, j) = static_cast<float>(q.x);
                my.at<float>(i, j) = static_cast<float>(q.y);
            }
        cv::convertMaps(mx, my, map_fast1_, map_fast2_, CV_16SC2);
        cv::remap(recorded_mask, mask_, mx, my, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    }
    if (cols_ < 8 || rows_ < 8)
        throw Error(cal.source + ": the region analysed is only " + std::to_string(cols_) + " x " +
                    std::to_string(rows_) + " px; expected at least 8 x 8 (check roi and the scale)");
}

void Rectifier::rectify(const cv::Mat& bgr, cv::Mat& grey) const {
    if (crop_) {
        cv::cvtColor(bgr(roi_), grey, cv::COLOR_BGR2GRAY);
    } else {
        cv::Mat full;
        cv::cvtColor(bgr, full, cv::COLOR_BGR2GRAY);
        cv::remap(full, grey, map_fast1_, map_fast2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    }
}

void Rectifier::rectify_colour(const cv::Mat& bgr, cv::Mat& out) const {
    if (crop_)
        out = bgr(roi_);
    else
        cv::remap(bgr, out, map_fast1_, map_fast2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

cv::Point2d Rectifier::to_recorded(double col, double row) const {
    if (crop_) return {roi_.x + col, roi_.y + row};
    return cal_->tank_to_recorded({x_of_col(col), y_of_row(row)});
}

} // namespace granval::vision
