#pragma once
// The region analysed, resampled onto a tank-aligned grid: column j is x = x0 + j * dx, row i is
// y = y0 - i * dy (row 0 at the top, the last row on the floor, y = 0), grey levels. Where the calibration is
// an axis-aligned scale with square pixels and no lens model, the grid is the image itself (a crop: exact and
// free); otherwise every frame is remapped through lens undistortion and the homography (cv::remap, maps
// computed once).
#include "granval/vision/calibration.hpp"

#include <opencv2/core.hpp>

namespace granval::vision {

class Rectifier {
public:
    Rectifier(const Calibration& cal, cv::Size frame);

    /// Grey rectified view of a BGR frame (8 bit, rows() x cols()).
    void rectify(const cv::Mat& bgr, cv::Mat& grey) const;
    /// Colour (BGR) rectified view of a BGR frame. Where the grid is a crop of the frame, `out` shares the
    /// frame's pixels (no copy): it is valid while `bgr` is.
    void rectify_colour(const cv::Mat& bgr, cv::Mat& out) const;

    [[nodiscard]] int cols() const { return cols_; }
    [[nodiscard]] int rows() const { return rows_; }
    [[nodiscard]] double x_of_col(double j) const { return x0_ + j * dx_; }
    [[nodiscard]] double y_of_row(double i) const { return y0_ - i * dy_; }
    [[nodiscard]] double col_of_x(double x) const { return (x - x0_) / dx_; }
    [[nodiscard]] double row_of_y(double y) const { return (y0_ - y) / dy_; }
    [[nodiscard]] double dx() const { return dx_; }
    [[nodiscard]] double dy() const { return dy_; }
    /// Rectified (col, row) to the recorded image's pixel coordinates (for overlays).
    [[nodiscard]] cv::Point2d to_recorded(double col, double row) const;
    /// Rectified mask of the calibration's masked regions (255 = ignore).
    [[nodiscard]] const cv::Mat& mask() const { return mask_; }
    [[nodiscard]] bool is_crop() const { return crop_; }

private:
    const Calibration* cal_;
    bool crop_ = false;
    cv::Rect roi_;
    cv::Mat map_fast1_, map_fast2_; // fixed-point maps for cv::remap
    int cols_ = 0, rows_ = 0;
    double x0_ = 0, y0_ = 0, dx_ = 1, dy_ = 1;
    cv::Mat mask_;
};

} // namespace granval::vision
