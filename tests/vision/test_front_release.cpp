#include "granval/vision/front_release.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace granval::vision;

TEST(Front, InterpolatesTheMinHeightCrossing) {
    std::vector<double> x, h;
    for (int i = 0; i <= 100; ++i)
        x.push_back(i * 0.001), h.push_back(std::max(0.0, 0.05 - 0.001 * i));
    // h = 0.05 - x crosses 0.002 at x = 0.048
    EXPECT_NEAR(front_position(x, h.data(), 0.002, +1), 0.048, 1e-12);
    std::vector<double> hr(h.rbegin(), h.rend());
    EXPECT_NEAR(front_position(x, hr.data(), 0.002, -1), 0.1 - 0.048, 1e-12);
}

TEST(Front, DetachedGrainsAheadOfThePileDoNotCount) {
    std::vector<double> x{0, 1, 2, 3, 4, 5, 6}, h{5, 5, 3, 0, 0, 4, 0};
    EXPECT_NEAR(front_position(x, h.data(), 1.0, +1), 2.0 + 2.0 / 3.0, 1e-12);
}

TEST(Front, UnknownSamplesStopAtTheLastKnown) {
    const double nan = std::nan("");
    std::vector<double> x{0, 1, 2, 3, 4}, h{5, 5, nan, nan, 0};
    EXPECT_DOUBLE_EQ(front_position(x, h.data(), 1.0, +1), 1.0);
    std::vector<double> none{0, 0, 0, 0, 0};
    EXPECT_TRUE(std::isnan(front_position(x, none.data(), 1.0, +1)));
}

TEST(Release, FoundWithinATenthOfAFrame) {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(1.0, 0.05);
    for (double t0_frames : {12.1, 12.5, 12.9, 20.37}) {
        std::vector<double> change{0.0};
        for (int k = 1; k < 40; ++k) {
            const double moved = std::clamp(k - t0_frames, 0.0, 1.0); // time the gate moved within frame k
            change.push_back(noise(rng) + 6.0 * moved);
        }
        const auto r = detect_release(change, 8, 500.0, {});
        ASSERT_TRUE(r.has_value());
        EXPECT_NEAR(r->t0 * 500.0, t0_frames, 0.1) << t0_frames;
    }
}

TEST(Release, NeverCrossedIsNothing) {
    std::vector<double> still(50, 1.0);
    for (std::size_t k = 0; k < still.size(); ++k)
        still[k] += 0.01 * static_cast<double>(k % 3);
    EXPECT_FALSE(detect_release(still, 8, 500.0, {}).has_value());
}

TEST(Release, ExtrapolatedBackWhenTheClipStartsAfterIt) {
    // Runout of a front accelerating from rest at 2 m/s^2 from t0 = -0.02 s, seen from frame 0 at 30 fps.
    const double fps = 30, t0 = -0.02;
    std::vector<double> r;
    for (int k = 0; k < 6; ++k)
        r.push_back(0.5 * 2.0 * std::pow(k / fps - t0, 2));
    const auto e = extrapolate_release(r, fps);
    ASSERT_TRUE(e.has_value());
    EXPECT_LT(e->t0, 0.0);
    EXPECT_LE(std::abs(e->t0 - t0), e->uncertainty);
    EXPECT_LT(e->uncertainty, 1.0 / fps);
    EXPECT_EQ(e->frames, 4);
    // A runout that does not grow gives no estimate.
    EXPECT_FALSE(extrapolate_release({0.02, 0.02, 0.019, 0.02}, fps).has_value());
}

TEST(Release, FromGrainsEscapingUnderThePlate) {
    // Escaped fraction: nothing in frames 0-3, grains from frame 4 on (a quarter of frame 5's in frame 4).
    const std::vector<double> escaped{0, 0, 0.01, 0, 0.1, 0.4, 0.6, 0.7};
    const auto r = release_from_escape(escaped, 100.0, 0.05);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->first_changed, 4);
    EXPECT_NEAR(r->t0, (4 - 0.25) / 100.0, 1e-12);
    // A single noisy frame is not the release, nor is a clip where no grains escape.
    EXPECT_FALSE(release_from_escape({0, 0.3, 0, 0, 0}, 100.0, 0.05).has_value());
}
