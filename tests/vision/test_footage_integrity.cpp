// Footage integrity: frames timed from their own numbers (image folders) so that a missing frame leaves a gap
// in t, duplicate numbers refused, undecodable or wrong-size frames skipped and counted with the extraction
// going on to the clip's end, --strict turning each of these into an error, the calibrated frame size and
// a release time after the clip refused.
#include "granval/core/error.hpp"
#include "granval/vision/analytic_collapse.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/extractor.hpp"
#include "granval/vision/renderer.hpp"
#include "granval/vision/video_source.hpp"
#include "test_support.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace granval::vision;
using granval::vision::test::error_of;
namespace fs = std::filesystem;

namespace {

// A new folder of its own under the system's temporary directory (mkdtemp: parallel runs never share one).
fs::path scratch(const std::string& name) {
    std::string pattern = (fs::temp_directory_path() / ("granval_footage_" + name + "_XXXXXX")).string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    return pattern;
}

// A short rendered image folder (frame_00000.png ...) and its CAL.
RenderResult png_clip(const fs::path& dir) {
    RenderOptions o;
    o.width = 240;
    o.height = 150;
    o.duration = 0.2;
    o.codec = "png";
    return render_footage(AnalyticCollapse::preset("dry").series(), o, dir);
}

fs::path frame_file(const RenderResult& r, int k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    return r.video / name;
}

struct Extraction {
    ExtractResult result;
    std::vector<std::string> warnings;
};

Extraction extract(const RenderResult& r, bool strict = false,
                   const std::vector<std::string>& overrides = {}) {
    Extraction run;
    ExtractOptions opt;
    opt.video = r.video;
    opt.strict = strict;
    opt.warn = [&](const std::string& m) { run.warnings.push_back(m); };
    run.result = extract_profiles(load_calibration(r.calibration, overrides), opt);
    return run;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
    for (const auto& l : lines)
        if (l.find(part) != std::string::npos) return true;
    return false;
}

} // namespace

TEST(FootageIntegrity, AMissingImageLeavesAGapInTimeNotAShift) {
    const fs::path dir = scratch("missing");
    const RenderResult r = png_clip(dir);
    const Extraction intact = extract(r);
    ASSERT_EQ(intact.result.frames_read, r.frames);
    EXPECT_EQ(intact.result.gaps, 0);
    const int gone = r.frames / 2;
    fs::remove(frame_file(r, gone));
    const Extraction holed = extract(r);
    EXPECT_EQ(holed.result.frames_read, r.frames - 1);
    EXPECT_EQ(holed.result.gaps, 1);
    EXPECT_EQ(holed.result.frames_missing, 1);
    EXPECT_EQ(holed.result.last_frame, r.frames - 1);
    EXPECT_EQ(holed.result.series.provenance.at("frame_gaps"), "1 (1 frames missing)");
    EXPECT_TRUE(
        any_contains(holed.warnings, "missing before image '" + frame_file(r, gone + 1).filename().string()))
        << (holed.warnings.empty() ? "" : holed.warnings.front());
    // Every frame keeps its own time: the video times (t + t0) of the remaining frames are the intact ones.
    const auto& a = intact.result.series;
    const auto& b = holed.result.series;
    ASSERT_EQ(b.t.size() + 1, a.t.size());
    for (std::size_t k = 0, j = 0; k < a.t.size(); ++k) {
        if (static_cast<int>(k) == gone) continue;
        EXPECT_NEAR(b.t[j] + b.t0, a.t[k] + a.t0, 1e-12) << "frame " << k;
        ++j;
    }
    // The step over the hole is two frame periods.
    EXPECT_NEAR(b.t[static_cast<std::size_t>(gone)] - b.t[static_cast<std::size_t>(gone) - 1], 2.0 / 100.0,
                1e-12);
    // --strict: the gap is an error naming the image.
    const std::string e = error_of([&] { extract(r, true); });
    EXPECT_NE(e.find("missing before image"), std::string::npos) << e;
    EXPECT_NE(e.find("--strict"), std::string::npos) << e;
}

TEST(FootageIntegrity, DuplicateFrameNumbersAreRefusedNamingBothFiles) {
    const fs::path dir = scratch("duplicate");
    const RenderResult r = png_clip(dir);
    fs::copy_file(frame_file(r, 20), r.video / "frame_20.png");
    const std::string e = error_of([&] { VideoSource src(r.video, 100.0); });
    EXPECT_NE(e.find("frame_00020.png"), std::string::npos) << e;
    EXPECT_NE(e.find("frame_20.png"), std::string::npos) << e;
    EXPECT_NE(e.find("same frame number 20"), std::string::npos) << e;
}

TEST(FootageIntegrity, AnUndecodableImageIsSkippedAndCountedToTheClipsEnd) {
    const fs::path dir = scratch("truncated_frame");
    const RenderResult r = png_clip(dir);
    const int bad = r.frames / 2;
    fs::resize_file(frame_file(r, bad), fs::file_size(frame_file(r, bad)) / 3);
    const Extraction run = extract(r);
    EXPECT_EQ(run.result.frames_skipped, 1);
    EXPECT_EQ(run.result.gaps, 0);
    EXPECT_EQ(run.result.frames_read, r.frames - 1);
    EXPECT_EQ(run.result.last_frame, r.frames - 1) << "the extraction stopped early";
    EXPECT_EQ(run.result.series.nt(), static_cast<std::size_t>(r.frames - 1));
    EXPECT_EQ(run.result.series.provenance.at("frames_skipped"), "1");
    EXPECT_TRUE(any_contains(run.warnings, "cannot be decoded (skipped)"));
    const std::string e = error_of([&] { extract(r, true); });
    EXPECT_NE(e.find("cannot be decoded"), std::string::npos) << e;
}

TEST(FootageIntegrity, AFrameOfAnotherSizeIsSkippedAndCounted) {
    const fs::path dir = scratch("resized_frame");
    const RenderResult r = png_clip(dir);
    const int bad = r.frames / 2 + 1;
    cv::Mat img = cv::imread(frame_file(r, bad).string()), small;
    cv::resize(img, small, {120, 75});
    ASSERT_TRUE(cv::imwrite(frame_file(r, bad).string(), small));
    const Extraction run = extract(r);
    EXPECT_EQ(run.result.frames_skipped, 1);
    EXPECT_EQ(run.result.last_frame, r.frames - 1);
    EXPECT_TRUE(any_contains(run.warnings, "is 120 x 75 px, the clip's first frame 240 x 150 px"));
    EXPECT_NE(error_of([&] { extract(r, true); }).find("120 x 75"), std::string::npos);
}

TEST(FootageIntegrity, AnUndecodableFirstFrameIsAnError) {
    const fs::path dir = scratch("first_frame");
    const RenderResult r = png_clip(dir);
    fs::resize_file(frame_file(r, 0), 40);
    const std::string e = error_of([&] { VideoSource src(r.video, 100.0); });
    EXPECT_NE(e.find("frame_00000.png"), std::string::npos) << e;
    EXPECT_NE(e.find("cannot be decoded"), std::string::npos) << e;
}

TEST(FootageIntegrity, TheCalibratedFrameSizeIsEnforced) {
    const fs::path dir = scratch("frame_size");
    const RenderResult r = png_clip(dir);
    // A CAL without the keys (0 = not recorded, as in files written before them): accepted, with a warning.
    const Extraction old = extract(r, false, {"video.frame_width=0", "video.frame_height=0"});
    EXPECT_TRUE(any_contains(old.warnings, "does not record the frame size")) << old.warnings.size();
    // The size the renderer records, and the same given explicitly: no warning about it.
    EXPECT_FALSE(any_contains(extract(r).warnings, "frame size"));
    const Extraction same = extract(r, false, {"video.frame_width=240", "video.frame_height=150"});
    EXPECT_FALSE(any_contains(same.warnings, "frame size"));
    // Another size: refused, naming both.
    const std::string e = error_of([&] {
        extract(r, false, {"video.frame_width=480", "video.frame_height=300"});
    });
    EXPECT_NE(e.find("240 x 150 px frames"), std::string::npos) << e;
    EXPECT_NE(e.find("480 x 300 px frames"), std::string::npos) << e;
    EXPECT_NE(error_of([&] { extract(r, false, {"video.frame_width=0"}); }).find("both"),
              std::string::npos);
}

TEST(FootageIntegrity, AReleaseAfterTheClipsLastFrameIsRefused) {
    const fs::path dir = scratch("late_t0");
    const RenderResult r = png_clip(dir);
    ExtractOptions opt;
    opt.video = r.video;
    opt.t0 = 100.0;
    const std::string e = error_of([&] { extract_profiles(load_calibration(r.calibration), opt); });
    EXPECT_NE(e.find("later than the clip's last frame"), std::string::npos) << e;
    EXPECT_NE(e.find("--t0"), std::string::npos) << e;
    opt.t0 = 0.1;
    EXPECT_NO_THROW(extract_profiles(load_calibration(r.calibration), opt));
}
