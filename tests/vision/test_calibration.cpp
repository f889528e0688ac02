#include "granval/core/error.hpp"
#include "granval/vision/calibration.hpp"
#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

using namespace granval::vision;
using granval::vision::test::error_of;

namespace {

const char* kScale =
    "[calibration]\nmethod = \"scale\"\n[scale]\nruler = [[100, 500], [200, 500], [300, 500]]\n"
    "spacing = 0.02\nfloor = [[100, 500], [300, 500]]\norigin_x = 0.0\n"
    "[roi]\nx_min = 0.0\nx_max = 0.1\ny_max = 0.05\n[tank]\ngate_x = 0.03\n";

} // namespace

TEST(Calibration, ScaleMapsRulerAndFloorAndRoundTrips) {
    const Calibration c = parse_calibration(kScale, "t.toml");
    EXPECT_NEAR(c.to_tank({300, 500}).x, 0.04, 1e-12);
    EXPECT_NEAR(c.to_tank({300, 500}).y, 0.0, 1e-12);
    EXPECT_NEAR(c.to_tank({100, 400}).y, 0.02, 1e-12); // 100 px up = 2 cm
    const cv::Point2d back = c.to_image(c.to_tank({123.4, 456.7}));
    EXPECT_NEAR(back.x, 123.4, 1e-9);
    EXPECT_NEAR(back.y, 456.7, 1e-9);
    EXPECT_NEAR(c.reprojection_rms_px, 0.0, 1e-9);
    EXPECT_NEAR(c.pixel_size_at({0.02, 0.01}), 0.0002, 1e-12);
}

TEST(Calibration, ATiltedFloorLineRotatesTheAxes) {
    std::string t = kScale;
    t.replace(t.find("floor = [[100, 500], [300, 500]]"), 32, "floor = [[100, 500], [300, 520]]");
    const Calibration c = parse_calibration(t, "t.toml");
    EXPECT_NEAR(c.to_tank({300, 520}).y, 0.0, 1e-12);
    EXPECT_GT(c.to_tank({300, 520}).x, 0.04);
}

TEST(Calibration, UnevenRulerTicksGiveAReprojectionRms) {
    std::string t = kScale;
    t.replace(t.find("[200, 500]"), 10, "[203, 500]");
    const Calibration c = parse_calibration(t, "t.toml");
    EXPECT_NEAR(c.reprojection_rms_px, std::sqrt(9.0 / 3.0), 1e-9);
}

TEST(Calibration, HomographyRecoversAKnownMapAndRoundTrips) {
    const cv::Matx33d truth(4000, 300, 50, -80, -3900, 600, 0.5, 1.2, 1.0);
    std::string img = "[", tank = "[";
    const std::vector<cv::Point2d> pts{{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.05}, {0.0, 0.05}, {0.05, 0.02}};
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const cv::Vec3d q = truth * cv::Vec3d(pts[i].x, pts[i].y, 1);
        img += (i ? ", [" : "[") + granval::config::format_real(q[0] / q[2]) + ", " +
               granval::config::format_real(q[1] / q[2]) + "]";
        tank += (i ? ", [" : "[") + granval::config::format_real(pts[i].x) + ", " +
                granval::config::format_real(pts[i].y) + "]";
    }
    const Calibration c = parse_calibration(
        "[calibration]\nmethod = \"homography\"\n[homography]\nimage = " + img + "]\ntank = " + tank +
            "]\n[roi]\nx_min = 0\nx_max = 0.1\ny_max = 0.05\n"
            "[tank]\ngate_x = 0.03\n",
        "h.toml");
    EXPECT_LT(c.reprojection_rms_px, 1e-4);
    const cv::Point2d p = c.to_tank(c.to_image({0.07, 0.03}));
    EXPECT_NEAR(p.x, 0.07, 1e-9);
    EXPECT_NEAR(p.y, 0.03, 1e-9);
}

TEST(Calibration, DegenerateInputsAreErrorsNamingTheFileAndKey) {
    std::string t = kScale;
    t.replace(t.find("floor = [[100, 500], [300, 500]]"), 32, "floor = [[100, 500], [100, 500]]");
    EXPECT_NE(error_of([&] { parse_calibration(t, "cal.toml"); }).find("'scale.floor'"), std::string::npos);
    const std::string collinear =
        "[calibration]\nmethod = \"homography\"\n[homography]\n"
        "image = [[0, 0], [10, 0], [20, 0], [0, 10]]\ntank = [[0, 0], [1, 0], [2, 0], [0, 1]]\n"
        "[tank]\ngate_x = 0.03\n";
    const std::string e = error_of([&] { parse_calibration(collinear, "cal.toml"); });
    EXPECT_NE(e.find("collinear"), std::string::npos) << e;
    EXPECT_NE(e.find("cal.toml"), std::string::npos) << e;
    EXPECT_NE(error_of([&] {
                  parse_calibration(std::string(kScale) + "[masks]\nrects = [1, 2, 3]\n", "c");
              }).find("quadruples"),
              std::string::npos);
    EXPECT_NE(error_of([&] {
                  parse_calibration(std::string(kScale) + "[temporal]\nwindow = 2\n", "c");
              }).find("odd"),
              std::string::npos);
    EXPECT_NE(error_of([&] { parse_calibration(kScale, "c", {"tank.flow_direction=0"}); }).find("+1 or -1"),
              std::string::npos);
}

TEST(Calibration, ARegionOutsideTheFrameIsAnError) {
    const Calibration c = parse_calibration(kScale, "cal.toml");
    EXPECT_NO_THROW(c.check_against_frame({640, 600}));
    const std::string e = error_of([&] { c.check_against_frame({320, 240}); });
    EXPECT_NE(e.find("maps outside the 320 x 240 frame"), std::string::npos) << e;
}

TEST(Calibration, LensDistortionRoundTrips) {
    Calibration c = parse_calibration(std::string(kScale) + "[lens]\ncamera = [800, 800, 320, 300]\n"
                                                            "distortion = [-0.2, 0.05, 0.001, -0.001, 0]\n",
                                      "cal.toml");
    ASSERT_TRUE(c.lens.enabled);
    const cv::Point2d p(500, 120);
    const cv::Point2d back = c.undistort(c.distort(p));
    EXPECT_NEAR(back.x, p.x, 1e-3);
    EXPECT_NEAR(back.y, p.y, 1e-3);
    EXPECT_GT(cv::norm(c.distort(p) - p), 1.0); // it does distort
}

TEST(Calibration, DocsListEveryKeyAsTheSchemaGeneratesIt) {
    std::ifstream in(std::string(GRANVAL_SOURCE_DIR) + "/docs/calibration.md");
    ASSERT_TRUE(in) << "docs/calibration.md is missing";
    std::stringstream buf;
    buf << in.rdbuf();
    EXPECT_NE(buf.str().find(calibration_schema().markdown()), std::string::npos)
        << "docs/calibration.md is out of date: paste the output of `granval calibrate --schema-markdown`";
}

TEST(Calibration, LensFromChessboardImages) {
    // A 9 x 6 inner-corner board (40 px squares) seen through four perspective views, written as images.
    const auto dir = std::filesystem::temp_directory_path() / "granval_test_vision_chessboard";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    cv::Mat board(7 * 40 + 80, 10 * 40 + 80, CV_8U, cv::Scalar(255));
    for (int r = 0; r < 7; ++r)
        for (int c = 0; c < 10; ++c)
            if ((r + c) % 2 == 0) board(cv::Rect(40 + c * 40, 40 + r * 40, 40, 40)).setTo(0);
    // Views of a pinhole camera (fx = fy = 600 px) at four poses: the board's image corners projected.
    const cv::Matx33d k(600, 0, 320, 0, 600, 240, 0, 0, 1);
    const std::vector<cv::Vec3d> rotations{
        {0.1, -0.2, 0.05}, {-0.25, 0.1, -0.1}, {0.2, 0.25, 0.0}, {-0.1, -0.3, 0.15}};
    std::vector<std::vector<cv::Point2f>> views;
    for (const cv::Vec3d& r : rotations) {
        // Board metric coordinates: the first inner corner (board pixel 80, 80) at the origin, 40 px = 1 cm.
        std::vector<cv::Point3d> object{{-0.02, -0.02, 0}, {0.1, -0.02, 0}, {0.1, 0.07, 0}, {-0.02, 0.07, 0}};
        std::vector<cv::Point2d> projected;
        cv::projectPoints(object, r, cv::Vec3d(-0.04, -0.025, 0.3), k, cv::noArray(), projected);
        views.push_back({projected.begin(), projected.end()});
    }
    std::vector<std::filesystem::path> images;
    const std::vector<cv::Point2f> corners{{0, 0},
                                           {static_cast<float>(board.cols), 0},
                                           {static_cast<float>(board.cols), static_cast<float>(board.rows)},
                                           {0, static_cast<float>(board.rows)}};
    for (std::size_t v = 0; v < views.size(); ++v) {
        cv::Mat img;
        cv::warpPerspective(board, img, cv::getPerspectiveTransform(corners, views[v]), {640, 480},
                            cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(255));
        images.push_back(dir / ("board_" + std::to_string(v) + ".png"));
        cv::imwrite(images.back().string(), img);
    }
    const LensModel lens = lens_from_chessboards(images, {9, 6}, 0.01);
    EXPECT_TRUE(lens.enabled);
    EXPECT_LT(lens.rms_px, 0.5);
    EXPECT_NEAR(lens.camera(0, 0), 600.0, 30.0); // the focal length the views were made with
    // Too few boards is an error naming the pattern.
    const std::string e = error_of([&] { lens_from_chessboards({images[0], images[1]}, {9, 6}, 0.01); });
    EXPECT_NE(e.find("at least 3"), std::string::npos) << e;
}

namespace {

// A homography CAL from four image/tank pairs over a 0.3 x 0.1 m region analysed.
std::string homography_cal(const std::string& image, const std::string& tank) {
    return "[calibration]\nmethod = \"homography\"\n[homography]\nimage = " + image + "\ntank = " + tank +
           "\n[roi]\nx_min = 0.0\nx_max = 0.3\ny_max = 0.1\n[tank]\ngate_x = 0.06\n";
}

constexpr const char* kSquareImage = "[[100, 400], [500, 400], [500, 100], [100, 100]]";

} // namespace

TEST(Calibration, AnOrientedHomographyIsAccepted) {
    EXPECT_NO_THROW(parse_calibration(
        homography_cal(kSquareImage, "[[0, 0], [0.3, 0], [0.3, 0.1], [0, 0.1]]"), "cal.toml"));
    // Mild perspective: still one orientation, no horizon in the region.
    EXPECT_NO_THROW(parse_calibration(homography_cal("[[100, 400], [500, 410], [480, 110], [110, 100]]",
                                                     "[[0, 0], [0.3, 0], [0.3, 0.1], [0, 0.1]]"),
                                      "cal.toml"));
}

TEST(Calibration, AFoldedHomographyIsRefusedAtLoad) {
    // Bow-tie: the last two tank points swapped.
    const std::string e = error_of([&] {
        parse_calibration(homography_cal(kSquareImage, "[[0, 0], [0.3, 0], [0, 0.1], [0.3, 0.1]]"),
                          "cal.toml");
    });
    EXPECT_NE(e.find("cal.toml"), std::string::npos) << e;
    EXPECT_NE(e.find("folds"), std::string::npos) << e;
    EXPECT_NE(e.find("horizon"), std::string::npos) << e;
}

TEST(Calibration, AMirroredHomographyIsRefusedAtLoad) {
    // Tank x runs to the left while y runs up: orientation-reversing, no fold.
    const std::string e = error_of([&] {
        parse_calibration(homography_cal(kSquareImage, "[[0.3, 0], [0, 0], [0, 0.1], [0.3, 0.1]]"),
                          "cal.toml");
    });
    EXPECT_NE(e.find("reverses orientation"), std::string::npos) << e;
}

TEST(Calibration, AHorizonInsideTheRegionIsRefused) {
    // A map whose horizon (the line sent to infinity) is the tank line x = 0.2, inside the region analysed:
    // tank -> image g = [[1, 0, 0], [0, -1, 0], [-5, 0, 1]], image -> tank its inverse.
    const cv::Matx33d g(1, 0, 0, 0, -1, 0, -5, 0, 1);
    const std::string e = error_of([&] { check_map_orientation(g.inv(), 0.0, 0.3, 0.1, "cal.toml"); });
    EXPECT_NE(e.find("horizon"), std::string::npos) << e;
    EXPECT_NO_THROW(check_map_orientation(g.inv(), 0.0, 0.15, 0.1, "cal.toml"));
}
