#include "bead_scene.hpp"
#include "granval/core/error.hpp"
#include "granval/vision/front_release.hpp"
#include "granval/vision/learned_segmentation.hpp"
#include "granval/vision/rectifier.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace granval::vision;
using namespace granval::vision::test;

namespace {

double standing(double x) {
    return x < 0.06 ? 0.05 : 0.0;
}
double slumped(double x) {
    return std::max(0.0, 0.045 - 0.3 * x);
}

struct Scored {
    double rmse_px = 0;
    int zeros_under_beads = 0; // columns reading 0 where beads stand more than a bead high
    std::vector<SurfaceSample> samples;
    std::vector<double> h;
};

Scored score(const Calibration& cal, const BeadFrame& first, const BeadFrame& later, double bead_px) {
    const Rectifier grid(cal, first.bgr.size());
    cv::Mat c0, c1;
    grid.rectify_colour(first.bgr, c0);
    const LearnedSegmentation seg(cal, grid, c0, "bead test");
    grid.rectify_colour(later.bgr, c1);
    std::vector<int> cols;
    for (int j = 0; j < grid.cols(); ++j)
        cols.push_back(j);
    Scored out;
    seg.locate(c1, cols, out.samples);
    double ss = 0;
    int n = 0;
    for (std::size_t c = 0; c < cols.size(); ++c) {
        const SurfaceSample& s = out.samples[c];
        const double h = !s.found ? NAN : s.grains ? std::max(0.0, grid.y_of_row(s.row)) : 0.0;
        out.h.push_back(h);
        const double truth = later.envelope[static_cast<std::size_t>(cols[c])];
        if (!std::isfinite(h)) continue;
        if (h == 0.0 && truth > bead_px * kBeadPixel) ++out.zeros_under_beads;
        ss += std::pow((h - truth) / kBeadPixel, 2), ++n;
    }
    out.rmse_px = std::sqrt(ss / std::max(1, n));
    return out;
}

} // namespace

TEST(LearnedSegmentation, BeadEnvelopeWithoutCombBothClassifiers) {
    const double d = 12;
    for (const char* method : {"gmm", "forest"}) {
        const Calibration cal =
            bead_calibration(d, std::string("[segmentation]\nmethod = \"") + method + "\"\n");
        const Scored r = score(cal, draw_beads(standing, d, true, 1), draw_beads(slumped, d, false, 2), d);
        // The bead-scale features reach a quarter bead past the beads: the surface reads ~0.15 D high.
        EXPECT_LT(r.rmse_px, 0.25 * d) << method;
        EXPECT_EQ(r.zeros_under_beads, 0) << method;
    }
}

TEST(LearnedSegmentation, GateBandUnknownWhileThePlateCoversIt) {
    const double d = 12;
    const Calibration cal = bead_calibration(d);
    const BeadFrame first = draw_beads(standing, d, true, 1);
    const Scored covered = score(cal, first, first, d);
    const Scored open = score(cal, first, draw_beads(slumped, d, false, 3), d);
    // Columns 120..127 (gate_x to gate_x + gate_width): unknown under the plate, measured once it is gone.
    EXPECT_FALSE(covered.samples[123].found);
    EXPECT_TRUE(open.samples[123].found);
    EXPECT_TRUE(covered.samples[60].found);
}

TEST(LearnedSegmentation, AnEmptyColumnRegionIsAnErrorNamingTheContrast) {
    const double d = 12;
    const Calibration cal = bead_calibration(d);
    const BeadFrame empty = draw_beads([](double) { return -1.0; }, d, false, 1);
    const Rectifier grid(cal, empty.bgr.size());
    cv::Mat c0;
    grid.rectify_colour(empty.bgr, c0);
    try {
        LearnedSegmentation seg(cal, grid, c0, "video 'empty.mp4'");
        FAIL() << "expected an error";
    } catch (const granval::Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("empty.mp4"), std::string::npos) << m;
        EXPECT_NE(m.find("% in brightness"), std::string::npos) << m;
        EXPECT_NE(m.find("tank.gate_x"), std::string::npos) << m;
    }
}

TEST(LearnedSegmentation, MissingGrainDiameterIsAnError) {
    try {
        (void)parse_calibration(
            "[calibration]\nmethod = \"scale\"\n[scale]\nruler = [[0, 150], [100, 150]]\nspacing = 0.05\n"
            "floor = [[0, 150], [100, 150]]\n[tank]\ngate_x = 0.06\n[segmentation]\nmethod = \"gmm\"\n",
            "cal.toml");
        FAIL() << "expected an error";
    } catch (const granval::Error& e) {
        EXPECT_NE(std::string(e.what()).find("tank.grain_diameter is missing or 0"), std::string::npos)
            << e.what();
    }
}

TEST(FrontPosition, GapsShorterThanMaxGapDoNotEndThePile) {
    const std::vector<double> x{0, 1, 2, 3, 4, 5, 6, 7};
    const std::vector<double> h{5, 4, 3, 0, 0, 3, 2, 0};
    EXPECT_NEAR(front_position(x, h.data(), 1.0, +1), 2.0 + 2.0 / 3.0, 1e-12); // no gap rule: ends at 2
    EXPECT_NEAR(front_position(x, h.data(), 1.0, +1, 3.5), 6.5, 1e-12);        // the gap of two is bridged
    EXPECT_NEAR(front_position(x, h.data(), 1.0, +1, 1.5), 2.0 + 2.0 / 3.0, 1e-12);
}
