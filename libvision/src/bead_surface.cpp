#include "granval/vision/bead_surface.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace granval::vision {

BeadSurface::BeadSurface(const BeadRules& rules, std::pair<int, int> gate_cols, const cv::Mat& mask,
                         const cv::Mat& plate_grey)
    : rules_(rules), gate_cols_(gate_cols), mask_(mask), plate_(plate_grey) {
    const int k = std::max(1, static_cast<int>(std::lround(rules_.closing_beads * rules_.bead_px))) | 1;
    kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k});
    floor_band_ = std::max(1, static_cast<int>(std::lround(0.5 * rules_.bead_px)));
    reach_ = floor_band_;
}

void BeadSurface::locate(const cv::Mat& p, const cv::Mat& grey, std::vector<SurfaceSample>& out) const {
    const int rows = p.rows, cols = p.cols, floor_row = rows - 1;
    cv::compare(p, 0.5, grains_, cv::CMP_GE);
    // Masked pixels continue the pixel below them, so a mask neither makes nor breaks the pile.
    for (int i = rows - 2; i >= 0; --i) {
        const unsigned char* m = mask_.ptr<unsigned char>(i);
        unsigned char* g = grains_.ptr<unsigned char>(i);
        const unsigned char* below = grains_.ptr<unsigned char>(i + 1);
        for (int j = 0; j < cols; ++j)
            if (m[j]) g[j] = below[j];
    }
    cv::morphologyEx(grains_, grains_, cv::MORPH_CLOSE, kernel_);
    const int n = cv::connectedComponents(grains_, labels_, 8, CV_32S);
    std::vector<unsigned char> pile(static_cast<std::size_t>(n), 0);
    for (int i = std::max(0, rows - floor_band_); i < rows; ++i) {
        const int* l = labels_.ptr<int>(i);
        for (int j = 0; j < cols; ++j)
            if (l[j] > 0) pile[static_cast<std::size_t>(l[j])] = 1;
    }
    const auto P = [&](int i, int j) { return static_cast<double>(p.at<float>(i, j)); };
    out.assign(static_cast<std::size_t>(cols), SurfaceSample{});
    for (int j = 0; j < cols; ++j) {
        SurfaceSample& s = out[static_cast<std::size_t>(j)];
        s.row = floor_row;
        if (j >= gate_cols_.first && j <= gate_cols_.second && !plate_.empty()) {
            int covered = 0;
            for (int i = 0; i < rows; ++i)
                covered += std::abs(static_cast<double>(grey.at<unsigned char>(i, j)) -
                                    plate_.at<unsigned char>(i, j)) < rules_.cover_tolerance;
            if (covered > rows / 5) {
                s.found = false;
                s.confidence = 0.0;
                continue;
            }
        }
        int top = -1;
        for (int i = 0; i < rows; ++i)
            if (pile[static_cast<std::size_t>(labels_.at<int>(i, j))]) {
                top = i;
                break;
            }
        if (top < 0) {
            double most = 0;
            for (int i = std::max(0, rows - floor_band_); i < rows; ++i)
                most = std::max(most, P(i, j));
            s.grains = false;
            s.confidence = std::clamp(1.0 - most, 0.0, 1.0);
            continue;
        }
        if (top == 0) { // pile up to the top of the grid: no surface seen
            s.found = false;
            s.confidence = 0.0;
            continue;
        }
        s.grains = true;
        const double a = P(top, j), b = P(top - 1, j);
        s.row = (a >= 0.5 && b < 0.5) ? top - (a - 0.5) / std::max(1e-6, a - b) : top - 0.5;
        double below = 0, above = 0;
        int nb = 0, na = 0;
        for (int i = top; i <= std::min(floor_row, top + reach_); ++i)
            below += P(i, j), ++nb;
        for (int i = std::max(0, top - reach_); i < top; ++i)
            above += P(i, j), ++na;
        s.confidence = std::clamp((nb ? below / nb : 1.0) - (na ? above / na : 0.0), 0.0, 1.0);
        for (int i = std::max(0, top - 2); i <= std::min(floor_row, top + 2); ++i)
            if (mask_.at<unsigned char>(i, j)) s.confidence = 0.0;
    }
}

} // namespace granval::vision
