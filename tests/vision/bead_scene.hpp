#pragma once
// A bead-level side view for the learned-segmentation tests: 400 x 160 px, 0.5 mm per px, floor at row 150,
// gate at x = 0.06 m, grains flowing +x. Beads are shaded discs of diameter `bead_px` with dark gaps between
// them, packed in rows under a profile; the wall behind has bright patches and speckle, and its mean
// brightness is close to the beads'. The truth is the upper envelope of the beads drawn.
#include "granval/vision/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace granval::vision::test {

inline constexpr double kBeadPixel = 0.0005;
inline constexpr int kBeadFloorRow = 150;

inline Calibration bead_calibration(double bead_px, const std::string& extra = "") {
    return parse_calibration(
        "[calibration]\nmethod = \"scale\"\n[scale]\nruler = [[0, 150], [100, 150]]\nspacing = 0.05\n"
        "floor = [[0, 150], [100, 150]]\n[roi]\nx_min = 0.0\nx_max = 0.199\ny_max = 0.07\n"
        "[tank]\ngate_x = 0.06\ngate_width = 0.004\ncolumn_height = 0.05\ngrain_diameter = " +
            std::to_string(bead_px * kBeadPixel) + "\n" + extra,
        "bead test calibration");
}

struct BeadFrame {
    cv::Mat bgr;
    std::vector<double> envelope; ///< m, per image column: top of the beads (0 where none)
};

/// Beads packed under h(x) (m); plate: draw the gate plate (columns 120..127) over everything.
inline BeadFrame draw_beads(const std::function<double(double)>& h, double bead_px, bool plate = false,
                            unsigned seed = 1) {
    const int W = 400, H = 160;
    cv::Mat f(H, W, CV_32F);
    cv::RNG rng(seed);
    // Wall: 150 grey with two bright patches and speckle.
    for (int v = 0; v < H; ++v)
        for (int u = 0; u < W; ++u) {
            const double patch = 60 * std::exp(-(std::pow(u - 250.0, 2) + std::pow(v - 70.0, 2)) / 800.0) +
                                 45 * std::exp(-(std::pow(u - 340.0, 2) + std::pow(v - 130.0, 2)) / 300.0);
            f.at<float>(v, u) = static_cast<float>(150 + patch);
        }
    cv::Mat speckle(H, W, CV_32F);
    rng.fill(speckle, cv::RNG::NORMAL, 0, 6);
    f += speckle;
    std::vector<double> env(static_cast<std::size_t>(W), 0.0);
    const double r = 0.5 * bead_px, dy = bead_px * 0.87;
    for (int layer = 0;; ++layer) {
        const double cy = kBeadFloorRow - r - layer * dy; // bead centre row
        if (cy - r < 2) break;
        const double offset = (layer % 2) ? r : 0.0;
        for (double cx = r + offset; cx < W - r; cx += bead_px) {
            const double jx = cx + rng.uniform(-0.1, 0.1) * bead_px;
            const double top_m = (kBeadFloorRow - (cy - r)) * kBeadPixel;
            if (top_m > h(jx * kBeadPixel) + 0.3 * bead_px * kBeadPixel) continue;
            for (int v = static_cast<int>(cy - r) - 1; v <= static_cast<int>(cy + r) + 1; ++v)
                for (int u = static_cast<int>(jx - r) - 1; u <= static_cast<int>(jx + r) + 1; ++u) {
                    if (u < 0 || u >= W || v < 0 || v >= H) continue;
                    const double d = std::hypot(u - jx, v - cy) / r;
                    if (d > 1.0) continue;
                    // Shaded bead: lit from above-left, dark rim (the gaps between beads are dark).
                    const double lit = 0.55 + 0.45 * std::max(0.0, 1 - d * d) - 0.25 * ((v - cy) / r) +
                                       0.2 * ((u - jx) < 0 ? 1 : 0) * (1 - d);
                    f.at<float>(v, u) = static_cast<float>(std::clamp(175 * lit, 20.0, 255.0));
                }
            for (int u = std::max(0, static_cast<int>(std::ceil(jx - r)));
                 u <= std::min(W - 1, static_cast<int>(std::floor(jx + r))); ++u) {
                const double top =
                    (kBeadFloorRow - (cy - std::sqrt(std::max(0.0, r * r - (u - jx) * (u - jx))))) *
                    kBeadPixel;
                env[static_cast<std::size_t>(u)] = std::max(env[static_cast<std::size_t>(u)], top);
            }
        }
    }
    for (int v = kBeadFloorRow + 1; v < H; ++v) // the floor
        f.row(v).setTo(90);
    if (plate) f(cv::Rect(120, 0, 8, kBeadFloorRow + 1)).setTo(205);
    cv::GaussianBlur(f, f, {0, 0}, 0.7);
    cv::Mat g8, bgr;
    f.convertTo(g8, CV_8U);
    cv::cvtColor(g8, bgr, cv::COLOR_GRAY2BGR);
    return {bgr, env};
}

} // namespace granval::vision::test
