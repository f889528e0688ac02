#include "granval/vision/learned_segmentation.hpp"

#include "granval/core/error.hpp"
#include "granval/vision/background_model.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace granval::vision {
namespace {

constexpr double kBeadWorkPx = 10.0; // bead diameter on the working grid
constexpr double kChanged = 12.0;    // grey levels: a pixel this far from the first frame has changed

const char* kind_name(ClassifierKind k) {
    return k == ClassifierKind::gmm ? "gmm" : "forest";
}

} // namespace

void LearnedSegmentation::prepare(const cv::Mat& bgr) const {
    if (bgr.size() == work_)
        bgr.copyTo(small_);
    else
        cv::resize(bgr, small_, work_, 0, 0, cv::INTER_AREA);
    cv::cvtColor(small_, grey_, cv::COLOR_BGR2GRAY);
    grain_features(small_, bead_px_, features_);
}

LearnedSegmentation::LearnedSegmentation(const Calibration& cal, const Rectifier& grid,
                                         const cv::Mat& first_bgr, const std::string& where) {
    const double d_px = cal.grain_diameter / grid.dy(); // bead diameter in rectified px
    const double factor = std::max(1.0, d_px / kBeadWorkPx);
    work_ = cv::Size(std::max(8, static_cast<int>(std::lround(grid.cols() / factor))),
                     std::max(8, static_cast<int>(std::lround(grid.rows() / factor))));
    sx_ = static_cast<double>(grid.cols()) / work_.width;
    sy_ = static_cast<double>(grid.rows()) / work_.height;
    bead_px_ = d_px / sy_;
    prepare(first_bgr);

    // Tank coordinates of working-grid pixel centres.
    const auto x_of = [&](int j) { return grid.x_of_col((j + 0.5) * sx_ - 0.5); };
    const auto y_of = [&](int i) { return grid.y_of_row((i + 0.5) * sy_ - 0.5); };
    cv::Mat mask;
    cv::resize(grid.mask(), mask, work_, 0, 0, cv::INTER_AREA);
    mask = mask > 0;
    const double d = cal.grain_diameter, dir = cal.flow_direction;
    const double upstream_end = dir > 0 ? cal.x_min : cal.x_max;
    const double gate_far = cal.gate_x + dir * cal.gate_width; // downstream face of the gate plate
    const double column_top = cal.column_height > 0 ? cal.column_height - d : 0.5 * cal.y_max;
    cv::Mat grains(work_, CV_8U, cv::Scalar(0)), background(work_, CV_8U, cv::Scalar(0));
    for (int i = 0; i < work_.height; ++i)
        for (int j = 0; j < work_.width; ++j) {
            if (mask.at<unsigned char>(i, j)) continue;
            const double x = x_of(j), y = y_of(i);
            const double up = (cal.gate_x - x) * dir; // > 0 upstream of the gate
            const bool in_column = up > 0.5 * d && std::abs(x - upstream_end) > 0.5 * d;
            if (in_column && y < column_top) grains.at<unsigned char>(i, j) = 255;
            const bool downstream = (x - gate_far) * dir > 0.5 * d;
            const bool above = in_column && cal.column_height > 0 && y > cal.column_height + d;
            if (downstream || above) background.at<unsigned char>(i, j) = 255;
        }
    const ClassifierKind kind =
        cal.settings.method == "forest" ? ClassifierKind::forest : ClassifierKind::gmm;
    classifier_ = std::make_unique<GrainClassifier>(kind, features_, grains, background, where);
    const Separation& s = classifier_->separation();
    if (s.held_out_accuracy < 0.8) {
        std::ostringstream msg;
        msg.precision(3);
        msg << where
            << ": the grains cannot be told from the background in the first frame: the column region "
            << "(upstream of tank.gate_x = " << cal.gate_x << " m, below " << column_top
            << " m) and the empty region (downstream of the gate) differ by " << 100 * s.brightness
            << " % in brightness and " << 100 * s.texture << " % in texture; the " << kind_name(kind)
            << " classifier gets " << 100 * s.held_out_accuracy
            << " % of held-out pixels right (expected >= 80 %). Check tank.gate_x and tank.flow_direction (a "
               "column region holding no grains, or an empty region full of grains, looks like this) and "
               "that the first frame shows the column standing";
        throw Error(msg.str());
    }
    // The gate band on the working grid; its first-frame grey level is the plate's look.
    const std::pair<int, int> g = gate_band_columns(grid, cal);
    const std::pair<int, int> gate_work{
        static_cast<int>(std::floor(g.first / sx_)),
        std::min(work_.width - 1, static_cast<int>(std::ceil(g.second / sx_)))};
    // The escape box: from the column face to a bead past the plate, one bead high on the floor.
    {
        const double c0 = grid.col_of_x(cal.gate_x) / sx_, c1 = grid.col_of_x(gate_far + dir * d) / sx_;
        const int j0 = std::clamp(static_cast<int>(std::floor(std::min(c0, c1))), 0, work_.width - 1);
        const int j1 = std::clamp(static_cast<int>(std::ceil(std::max(c0, c1))), j0 + 1, work_.width);
        const int i0 = std::clamp(static_cast<int>(std::floor(work_.height - bead_px_)), 0, work_.height - 1);
        escape_box_ = cv::Rect(j0, i0, j1 - j0, work_.height - i0);
    }
    BeadRules rules;
    rules.bead_px = bead_px_;
    rules.closing_beads = cal.settings.closing_beads;
    first_grey_ = grey_.clone();
    surface_ = std::make_unique<BeadSurface>(rules, gate_work, mask, first_grey_);
}

void LearnedSegmentation::locate(const cv::Mat& bgr, const std::vector<int>& columns,
                                 std::vector<SurfaceSample>& out) const {
    prepare(bgr);
    classifier_->probability(features_, p_);
    surface_->locate(p_, grey_, work_samples_);
    // Grains where the first frame showed none: grain pixels that changed since the first frame.
    cv::absdiff(grey_(escape_box_), first_grey_(escape_box_), changed_);
    cv::bitwise_and(changed_ >= kChanged, p_(escape_box_) >= 0.5f, changed_);
    escaped_ = static_cast<double>(cv::countNonZero(changed_)) /
               static_cast<double>(std::max(1, escape_box_.area()));
    out.resize(columns.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
        const int jw = std::clamp(static_cast<int>(std::floor((columns[c] + 0.5) / sx_)), 0, work_.width - 1);
        SurfaceSample s = work_samples_[static_cast<std::size_t>(jw)];
        s.row = (s.row + 0.5) * sy_ - 0.5;
        out[c] = s;
    }
}

} // namespace granval::vision
