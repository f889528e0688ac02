#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/vision/analytic_collapse.hpp"
#include "granval/vision/bead_renderer.hpp"
#include "granval/vision/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

using namespace granval;
using namespace granval::vision;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("granval_bead_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A clean bead render (no noise, no blur, PNG frames) of the analytic dry collapse.
RenderResult clean_render(const fs::path& dir, double fps, double duration, unsigned seed = 3) {
    RenderOptions o;
    o.width = 200;
    o.height = 120;
    o.fps = fps;
    o.duration = duration;
    o.still_frames = 2;
    o.noise = 0;
    o.blur = 0;
    o.codec = "png";
    o.timestamp = false;
    o.grains_px = 7;
    o.seed = seed;
    return render_footage(AnalyticCollapse::preset("dry").series(), o, dir);
}

} // namespace

TEST(BeadEnvelope, IsTheTopOfTheHighestBeadOverEachX) {
    const std::vector<Bead> beads{{0.010, 0.002, 0.002, 1, 0, 1}, {0.013, 0.004, 0.002, 1, 0, 2}};
    std::vector<double> h;
    bead_envelope(beads, 0.0, 0.0005, 41, h);
    EXPECT_DOUBLE_EQ(h[15], 0.0);                                          // x = 7.5 mm: left of both
    EXPECT_NEAR(h[20], 0.004, 1e-12);                                      // x = 10 mm: top of the first
    EXPECT_NEAR(h[21], 0.002 + std::sqrt(0.002 * 0.002 - 0.25e-6), 1e-12); // x = 10.5 mm: first bead's side
    EXPECT_NEAR(h[26], 0.006, 1e-12);                                      // x = 13 mm: the second bead's top
    EXPECT_DOUBLE_EQ(h[32], 0.0);                                          // x = 16 mm: right of both
}

TEST(BeadPacking, BeadsLieUnderTheProfileSupportedAndBehindTheFace) {
    BeadPacking p;
    p.diameter = 0.004;
    p.wall_x = 0.0;
    const auto h = [](double x) { return x < 0.06 ? 0.03 : 0.0; };
    std::vector<Bead> beads, again, other;
    beads_under_profile(h, -0.01, 0.1, 0.0, 0.06, 0.03, p, beads);
    ASSERT_GT(beads.size(), 50u);
    for (const Bead& b : beads) {
        EXPECT_LE(b.y, h(b.x) - p.diameter / 6 + 1e-12);
        EXPECT_GE(b.x - b.r, 0.0 - 1e-12);  // not behind the end wall
        EXPECT_LE(b.x + b.r, 0.06 + 1e-12); // not through the gate
        if (b.y > 0.6 * p.diameter) {       // a bead of the layer below within reach
            const bool supported = std::any_of(beads.begin(), beads.end(), [&](const Bead& c) {
                return c.y < b.y - 0.5 * p.diameter && std::abs(c.x - b.x) < 0.9 * p.diameter;
            });
            EXPECT_TRUE(supported) << b.x << " " << b.y;
        }
    }
    std::vector<double> env;
    bead_envelope(beads, 0.005, 0.0005, 90, env); // x in [5, 50) mm
    for (double e : env) {
        EXPECT_GT(e, 0.03 - 1.5 * p.diameter); // a notch between two beads of the top layer
        EXPECT_LT(e, 0.03 + p.diameter / 3);
    }
    beads_under_profile(h, -0.01, 0.1, 0.0, 0.06, 0.03, p, again);
    ASSERT_EQ(again.size(), beads.size());
    EXPECT_DOUBLE_EQ(again[17].x, beads[17].x); // deterministic given the seed
    p.seed = 2;
    beads_under_profile(h, -0.01, 0.1, 0.0, 0.06, 0.03, p, other);
    EXPECT_NE(other[17].x, beads[17].x);
}

TEST(BeadPacking, RollingBeadsStayAheadOfTheFrontOnTheFloor) {
    BeadPacking p;
    p.diameter = 0.004;
    std::vector<Bead> beads;
    rolling_beads(0.1, 0.005, 3, p, beads); // the front has moved less than two beads
    EXPECT_TRUE(beads.empty());
    rolling_beads(0.1, 0.04, 3, p, beads);
    ASSERT_EQ(beads.size(), 3u);
    for (const Bead& b : beads) {
        EXPECT_NEAR(b.y, b.r, 1e-12);
        EXPECT_GT(b.x - b.r - 0.1, 0.5 * p.diameter); // a gap of half a bead at least
    }
}

TEST(BeadParticles, ReadFromParticlesH5AndInterpolatedInTime) {
    const fs::path dir = fresh_dir("particles");
    const fs::path file = dir / "particles.h5";
    {
        h5::Handle f = h5::create_file(file);
        h5::Handle snaps = h5::create_group(f, "snapshots");
        for (int k = 0; k < 2; ++k) {
            h5::Handle g = h5::create_group(snaps, "00000" + std::to_string(k));
            h5::write_attribute(g, "time", 0.1 * k);
            h5::Handle s = h5::create_group(g, "soil");
            const std::vector<double> pos{0.01 + 0.01 * k, 0.001, 0, 0.02, 0.003, 0};
            h5::write_dataset(s, "position", pos.data(), {2, 3});
        }
        h5::close_file(f, file);
    }
    const ParticleFrames pf = read_particle_frames(file, "soil");
    ASSERT_EQ(pf.t.size(), 2u);
    BeadPacking p;
    p.diameter = 0.004;
    p.wall_x = -1;
    std::vector<Bead> beads;
    beads_from_particles(pf, 0.05, p, beads);
    ASSERT_EQ(beads.size(), 2u);
    EXPECT_NEAR(beads[0].x, 0.015, 1e-12);
    EXPECT_NEAR(beads[0].y, 0.002, 1e-12); // the lowest particle's bead sits on the floor
    EXPECT_NEAR(beads[1].y, 0.004, 1e-12);
    try {
        (void)read_particle_frames(file, "water");
        FAIL() << "expected an error";
    } catch (const granval::Error& e) {
        EXPECT_NE(std::string(e.what()).find("no particle set 'water'"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST(BeadRender, TruthIsTheEnvelopeOfTheBeadsDrawnNotTheInputProfile) {
    const fs::path dir = fresh_dir("truth");
    const RenderResult r = clean_render(dir, 100, 0.05);
    const ProfileSeries truth = read_profile_series(r.truth);
    ASSERT_EQ(truth.provenance.count("truth_definition"), 1u);
    const double px = r.pixel_size, d = 7 * px;
    const AnalyticCollapse a = AnalyticCollapse::preset("dry");
    // The standing column (frame 0): where the top is flat, the envelope of beads is bumpy at the bead
    // scale and within a bead of the profile.
    cv::Mat frame = cv::imread((r.video / "frame_00000.png").string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(frame.empty());
    const double floor_row = frame.rows * 0.9; // v of y = 0 (floor_strip 0.1)
    double lo = 1, hi = 0;
    int checked = 0, agree = 0;
    for (std::size_t i = 0; i < truth.nx(); ++i) {
        const double x = truth.x[i];
        if (x < 0.01 || x > 0.05) continue;
        const double h = truth.h_at(0, i);
        lo = std::min(lo, h), hi = std::max(hi, h);
        EXPECT_NEAR(h, a.height(x, -1), 1.5 * d);
        // The picture agrees with the truth: wall 1.5 px above the envelope, beads 1.5 px below it.
        const double u = (x - (-0.01)) / px - 0.5; // x_left = wall - 0.01 = -0.01
        const int col = static_cast<int>(std::lround(u));
        if (std::abs(u - col) > 0.1) continue;
        // The wall is cool (blue above red), the beads and the gaps between them are warm.
        const auto warmth = [&](double row) {
            const cv::Vec3b c = frame.at<cv::Vec3b>(static_cast<int>(std::lround(row)), col);
            return static_cast<int>(c[2]) - static_cast<int>(c[0]);
        };
        EXPECT_LT(warmth(floor_row - h / px - 1.5), -4) << "x " << x;
        agree += warmth(floor_row - h / px + 1.5) > 0; // not where a bead's side is steep
        ++checked;
    }
    EXPECT_GT(checked, 10);
    EXPECT_GE(agree, 0.9 * checked);
    EXPECT_GT(hi - lo, 0.2 * d); // bumps of the top layer, which the input profile (flat) has not
    fs::remove_all(dir);
}

TEST(BeadRender, DeterministicGivenASeedAndMotionBlurredAtLowFrameRates) {
    const fs::path a = fresh_dir("seed_a"), b = fresh_dir("seed_b"), c = fresh_dir("seed_c");
    const RenderResult ra = clean_render(a, 30, 0.2), rb = clean_render(b, 30, 0.2),
                       rc = clean_render(c, 30, 0.2, 4);
    const auto read = [](const RenderResult& r) {
        return cv::imread((r.video / "frame_00004.png").string());
    };
    EXPECT_EQ(cv::norm(read(ra), read(rb), cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(read(ra), read(rc), cv::NORM_INF), 0.0);
    const ProfileSeries truth = read_profile_series(ra.truth);
    EXPECT_NE(truth.provenance.at("truth_definition").find("averaged over the 10 sub-frames"),
              std::string::npos)
        << truth.provenance.at("truth_definition");
    for (const fs::path& d : {a, b, c})
        fs::remove_all(d);
}

TEST(BeadRender, AClipCutAfterTheReleaseHasItsT0BeforeTheFirstFrame) {
    const fs::path dir = fresh_dir("cut");
    RenderOptions o;
    o.width = 160;
    o.height = 100;
    o.codec = "png";
    o.grains_px = 6;
    o.duration = 0.1;
    o.start_after = 0.03;
    const RenderResult r = render_footage(AnalyticCollapse::preset("dry").series(), o, dir);
    EXPECT_NEAR(r.t0, -0.03, 1e-12);
    EXPECT_EQ(r.frames, 8); // 0.03 .. 0.10 s at 100 fps
    const ProfileSeries truth = read_profile_series(r.truth);
    EXPECT_NEAR(truth.t.front(), 0.03, 1e-12);
    o.start_after = 0.2;
    EXPECT_THROW(render_footage(AnalyticCollapse::preset("dry").series(), o, dir), granval::Error);
    fs::remove_all(dir);
}
