#include "granval/vision/calibration.hpp"

#include "granval/core/error.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace granval::vision {
namespace {

std::vector<cv::Point2d> points(const std::vector<double>& flat) {
    std::vector<cv::Point2d> out;
    for (std::size_t i = 0; i + 1 < flat.size(); i += 2)
        out.emplace_back(flat[i], flat[i + 1]);
    return out;
}

cv::Point2d apply(const cv::Matx33d& h, cv::Point2d p) {
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    return {q[0] / q[2], q[1] / q[2]};
}

} // namespace

cv::Point2d Calibration::to_tank(cv::Point2d image_px) const {
    return apply(image_to_tank, image_px);
}
cv::Point2d Calibration::to_image(cv::Point2d tank_m) const {
    return apply(image_to_tank.inv(), tank_m);
}

cv::Point2d Calibration::undistort(cv::Point2d recorded_px) const {
    if (!lens.enabled) return recorded_px;
    std::vector<cv::Point2d> in{recorded_px}, out;
    cv::undistortPoints(in, out, cv::Mat(lens.camera), lens.distortion, cv::noArray(), cv::Mat(lens.camera));
    return out[0];
}

cv::Point2d Calibration::distort(cv::Point2d undistorted_px) const {
    if (!lens.enabled) return undistorted_px;
    const cv::Matx33d& k = lens.camera;
    const cv::Point3d normalised((undistorted_px.x - k(0, 2)) / k(0, 0),
                                 (undistorted_px.y - k(1, 2)) / k(1, 1), 1.0);
    std::vector<cv::Point3d> in{normalised};
    std::vector<cv::Point2d> out;
    cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(k), lens.distortion, out);
    return out[0];
}

double Calibration::pixel_size_at(cv::Point2d tank_m) const {
    const cv::Point2d p = to_image(tank_m);
    const cv::Point2d a = to_tank(p), bx = to_tank(p + cv::Point2d(1, 0)),
                      by = to_tank(p + cv::Point2d(0, 1));
    const double det = (bx.x - a.x) * (by.y - a.y) - (bx.y - a.y) * (by.x - a.x);
    return std::sqrt(std::abs(det));
}

void Calibration::check_against_frame(cv::Size frame) const {
    const std::vector<cv::Point2d> corners{{x_min, 0.0}, {x_max, 0.0}, {x_max, y_max}, {x_min, y_max}};
    for (const cv::Point2d& c : corners) {
        const cv::Point2d p = tank_to_recorded(c);
        if (!(p.x >= -0.5 && p.y >= -0.5 && p.x <= frame.width - 0.5 && p.y <= frame.height - 0.5)) {
            std::ostringstream msg;
            msg << source << ": the region analysed maps outside the " << frame.width << " x " << frame.height
                << " frame: tank point (" << c.x << ", " << c.y << ") m lands at image (" << p.x << ", "
                << p.y << ") px; shrink roi.x_min/x_max/y_max or check the calibration points";
            throw Error(msg.str());
        }
    }
    // Orientation: tank +y must point up in the image, and the pixel size must not vary wildly (folded or
    // near-singular homography).
    double p0 = pixel_size_at({x_min, 0.0}), p1 = p0;
    for (const cv::Point2d& c : corners) {
        const double p = pixel_size_at(c);
        p0 = std::isfinite(p) ? std::min(p0, p) : 0.0;
        p1 = std::isfinite(p) ? std::max(p1, p) : p1;
    }
    const cv::Point2d up = to_image({x_min, y_max}) - to_image({x_min, 0.0});
    if (!(p0 > 0 && p1 > 0) || p1 / p0 > 4 || !(up.y < 0)) {
        std::ostringstream msg;
        msg << source << ": the calibration is degenerate over the region analysed (pixel size from " << p0
            << " to " << p1 << " m over its corners; expected a non-singular map, the pixel size varying "
            << "at most four-fold, with tank +y pointing up in the image)";
        throw Error(msg.str());
    }
}

void Calibration::check_frame_size(cv::Size frame, const std::string& where,
                                   const std::function<void(const std::string&)>& warn) const {
    if (frame_size.area() == 0) {
        warn(source +
             " does not record the frame size it was made for (video.frame_width, "
             "video.frame_height); " +
             where + " has " + std::to_string(frame.width) + " x " + std::to_string(frame.height) +
             " px frames, taken as the calibrated size (granval calibrate --check VIDEO records it)");
        return;
    }
    if (frame != frame_size)
        throw Error(
            where + " has " + std::to_string(frame.width) + " x " + std::to_string(frame.height) +
            " px frames, but " + source + " was made for " + std::to_string(frame_size.width) + " x " +
            std::to_string(frame_size.height) +
            " px frames (video.frame_width, video.frame_height); a rescaled or cropped clip maps pixels "
            "to the wrong tank metres: calibrate on this clip's frames");
}

void check_map_orientation(const cv::Matx33d& image_to_tank, double x_min, double x_max, double y_max,
                           const std::string& where) {
    // Tank -> image: g; its Jacobian determinant at a tank point is det(g) / w^3 (w: the homogeneous weight
    // of the image point), in image coordinates with v down. The weight is affine in the tank point, so it
    // keeps one sign over the (convex) region iff it has that sign at the four corners.
    const cv::Matx33d g = image_to_tank.inv();
    const double det = cv::determinant(g);
    const std::vector<cv::Point2d> corners{{x_min, 0.0}, {x_max, 0.0}, {x_max, y_max}, {x_min, y_max}};
    std::vector<double> w;
    for (const cv::Point2d& c : corners)
        w.push_back(g(2, 0) * c.x + g(2, 1) * c.y + g(2, 2));
    const double scale = std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2]), std::abs(w[3])});
    for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t j = i + 1; j < 4; ++j)
            if (!(w[i] * w[j] > 1e-12 * scale * scale)) {
                std::ostringstream msg;
                msg << where
                    << ": the map folds over the region analysed: its horizon (the image line sent to "
                    << "infinity) passes between tank corners (" << corners[i].x << ", " << corners[i].y
                    << ") and (" << corners[j].x << ", " << corners[j].y
                    << ") m; expected a homography without a fold (bow-tie: check that homography.image and "
                       "homography.tank list the points in the same order)";
                throw Error(msg.str());
            }
    // Image->tank with v up is orientation-preserving iff tank->image with v down has det < 0.
    if (!(det / (w[0] * w[0] * w[0]) < 0) || !std::isfinite(det)) {
        std::ostringstream msg;
        msg << where << ": the map reverses orientation over the region analysed (tank x, y form a mirror "
            << "image of the image's right and up; Jacobian determinant of image -> tank "
            << -det / (w[0] * w[0] * w[0]) << " at (" << x_min << ", 0) m); expected tank +x and +y to turn "
            << "like the image's right and up: check the point pairs' order, and mirror footage filmed "
               "through "
               "the back of the tank";
        throw Error(msg.str());
    }
}

cv::Matx33d scale_calibration(const std::vector<cv::Point2d>& ruler, double spacing,
                              const std::vector<cv::Point2d>& floor, double origin_x, double* rms_px,
                              const std::string& where) {
    if (ruler.size() < 2)
        throw Error(where + ": key 'scale.ruler' holds " + std::to_string(ruler.size()) +
                    " points; expected at least 2 ruler points with a known spacing");
    if (floor.size() != 2)
        throw Error(where + ": key 'scale.floor' holds " + std::to_string(floor.size()) +
                    " points; expected exactly 2 points on the floor line");
    const double span_px = cv::norm(ruler.back() - ruler.front());
    const double span_m = spacing * static_cast<double>(ruler.size() - 1);
    if (!(span_px > 1.0))
        throw Error(where + ": the ruler points of 'scale.ruler' are " + std::to_string(span_px) +
                    " px apart; expected distinct points (at least 1 px apart)");
    const cv::Point2d along = floor[1] - floor[0];
    const double floor_len = cv::norm(along);
    if (!(floor_len > 1.0))
        throw Error(where + ": the two points of 'scale.floor' are " + std::to_string(floor_len) +
                    " px apart; expected two distinct points on the floor line");
    const double s = span_m / span_px; // m per px
    const cv::Point2d u = along / floor_len;
    const double tilt = std::atan2(std::abs(u.y), std::abs(u.x)) * 180.0 / CV_PI;
    if (tilt > 45.0) {
        std::ostringstream msg;
        msg << where << ": the points of 'scale.floor' (" << floor[0] << ", " << floor[1]
            << ") give a floor line " << tilt
            << " degrees from the image horizontal: degenerate floor points; expected two points along the "
               "floor line of a side view, the second further along tank +x";
        throw Error(msg.str());
    }
    const cv::Point2d n(u.y, -u.x); // image direction of tank +y (up)
    // tank = s * [u; n] (p - f0) + (origin_x, 0)
    cv::Matx33d h(s * u.x, s * u.y, 0, s * n.x, s * n.y, 0, 0, 0, 1);
    const cv::Vec3d shift = h * cv::Vec3d(floor[0].x, floor[0].y, 1.0);
    h(0, 2) = origin_x - shift[0];
    h(1, 2) = -shift[1];
    h(2, 2) = 1.0;
    // RMS: each ruler point against its ideal position spacing * i along the ruler from the first one.
    double sum = 0;
    const cv::Point2d dir = (ruler.back() - ruler.front()) / span_px;
    for (std::size_t i = 0; i < ruler.size(); ++i) {
        const cv::Point2d ideal = ruler.front() + dir * (spacing * static_cast<double>(i) / s);
        sum += std::pow(cv::norm(ruler[i] - ideal), 2);
    }
    if (rms_px) *rms_px = std::sqrt(sum / static_cast<double>(ruler.size()));
    return h;
}

cv::Matx33d homography_calibration(const std::vector<cv::Point2d>& image,
                                   const std::vector<cv::Point2d>& tank, double* rms_px,
                                   const std::string& where) {
    if (image.size() < 4 || image.size() != tank.size())
        throw Error(where + ": 'homography.image' holds " + std::to_string(image.size()) +
                    " points and 'homography.tank' " + std::to_string(tank.size()) +
                    "; expected the same number, at least 4");
    // Degenerate sets: three of four points on one line give no homography.
    for (std::size_t a = 0; a < image.size(); ++a)
        for (std::size_t b = a + 1; b < image.size(); ++b)
            for (std::size_t c = b + 1; c < image.size(); ++c) {
                const auto area = [](cv::Point2d p, cv::Point2d q, cv::Point2d r) {
                    return std::abs((q - p).cross(r - p)) / 2;
                };
                if (image.size() == 4 &&
                    (area(image[a], image[b], image[c]) < 1.0 || area(tank[a], tank[b], tank[c]) < 1e-10))
                    throw Error(where + ": homography points " + std::to_string(a + 1) + ", " +
                                std::to_string(b + 1) + ", " + std::to_string(c + 1) +
                                " lie on one line (degenerate); expected four points, no three collinear");
            }
    const cv::Mat h = cv::findHomography(image, tank, 0);
    if (h.empty())
        throw Error(where +
                    ": no homography fits the points of 'homography.image' / 'homography.tank' (degenerate)");
    cv::Matx33d hm(h);
    hm *= 1.0 / hm(2, 2);
    const cv::Matx33d inv = hm.inv();
    double sum = 0;
    for (std::size_t i = 0; i < image.size(); ++i)
        sum += std::pow(cv::norm(apply(inv, tank[i]) - image[i]), 2);
    if (rms_px) *rms_px = std::sqrt(sum / static_cast<double>(image.size()));
    return hm;
}

LensModel lens_from_chessboards(const std::vector<std::filesystem::path>& images, cv::Size pattern,
                                double square) {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<cv::Point3f> board;
    for (int r = 0; r < pattern.height; ++r)
        for (int c = 0; c < pattern.width; ++c)
            board.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.0f);
    cv::Size size;
    std::string skipped;
    for (const auto& path : images) {
        const cv::Mat img = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
        if (img.empty()) throw Error("chessboard image '" + path.string() + "' cannot be read");
        if (size.area() && img.size() != size)
            throw Error("chessboard image '" + path.string() + "' is " + std::to_string(img.cols) + " x " +
                        std::to_string(img.rows) + " px; expected the size of the others");
        size = img.size();
        std::vector<cv::Point2f> found;
        if (!cv::findChessboardCorners(img, pattern, found)) {
            skipped += " " + path.filename().string();
            continue;
        }
        cv::cornerSubPix(img, found, {5, 5}, {-1, -1},
                         {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01});
        corners.push_back(found);
        object.push_back(board);
    }
    if (corners.size() < 3)
        throw Error("lens calibration: the " + std::to_string(pattern.width) + " x " +
                    std::to_string(pattern.height) + " chessboard was found in " +
                    std::to_string(corners.size()) + " images; expected at least 3 (not found in:" + skipped +
                    ")");
    cv::Mat k, dist;
    std::vector<cv::Mat> rv, tv;
    LensModel lens;
    lens.rms_px = cv::calibrateCamera(object, corners, size, k, dist, rv, tv);
    lens.enabled = true;
    lens.camera = cv::Matx33d(k);
    lens.distortion.assign(dist.begin<double>(), dist.end<double>());
    return lens;
}

Calibration parse_calibration(const std::string& toml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides) {
    const config::Config c = config::parse(calibration_schema(), toml_text, source_name, overrides);
    Calibration cal;
    cal.source = source_name;
    cal.method = c.string("calibration.method");
    if (cal.method == "scale") {
        cal.image_to_tank = scale_calibration(points(c.list("scale.ruler")), c.real("scale.spacing"),
                                              points(c.list("scale.floor")), c.real("scale.origin_x"),
                                              &cal.reprojection_rms_px, source_name);
        cal.measured_points = points(c.list("scale.ruler"));
        for (const cv::Point2d& p : points(c.list("scale.floor")))
            cal.measured_points.push_back(p);
    } else {
        cal.image_to_tank =
            homography_calibration(points(c.list("homography.image")), points(c.list("homography.tank")),
                                   &cal.reprojection_rms_px, source_name);
        cal.measured_points = points(c.list("homography.image"));
    }
    const std::vector<double>& cam = c.list("lens.camera");
    if (!cam.empty()) {
        if (cam.size() != 4 || !(cam[0] > 0 && cam[1] > 0))
            throw Error(source_name + ": key 'lens.camera' must be [fx, fy, cx, cy] with fx, fy > 0 px");
        cal.lens.enabled = true;
        cal.lens.camera = cv::Matx33d(cam[0], 0, cam[2], 0, cam[1], cam[3], 0, 0, 1);
        cal.lens.distortion = c.list("lens.distortion");
        const std::size_t nd = cal.lens.distortion.size();
        if (nd != 4 && nd != 5 && nd != 8)
            throw Error(source_name + ": key 'lens.distortion' holds " + std::to_string(nd) +
                        " coefficients; expected 4, 5 or 8 (OpenCV's order)");
        cal.lens.rms_px = c.real("lens.rms_px");
    }
    cal.x_min = c.real("roi.x_min");
    cal.x_max = c.real("roi.x_max");
    cal.y_max = c.real("roi.y_max");
    if (!(cal.x_max > cal.x_min))
        throw Error(source_name + ": roi.x_max = " + config::format_real(cal.x_max) +
                    " m must exceed roi.x_min = " + config::format_real(cal.x_min) + " m");
    cal.output_dx = c.real("output.dx");
    cal.gate_x = c.real("tank.gate_x");
    cal.gate_width = c.real("tank.gate_width");
    cal.flow_direction = static_cast<int>(c.integer("tank.flow_direction"));
    cal.synthetic = c.boolean("video.synthetic");
    if (cal.flow_direction == 0)
        throw Error(source_name + ": key 'tank.flow_direction' = 0; expected +1 or -1");
    if (!(cal.gate_x > cal.x_min && cal.gate_x < cal.x_max))
        throw Error(source_name + ": tank.gate_x = " + config::format_real(cal.gate_x) +
                    " m lies outside the region analysed [" + config::format_real(cal.x_min) + ", " +
                    config::format_real(cal.x_max) + "] m");
    check_map_orientation(cal.image_to_tank, cal.x_min, cal.x_max, cal.y_max, source_name);
    cal.frame_size = {static_cast<int>(c.integer("video.frame_width")),
                      static_cast<int>(c.integer("video.frame_height"))};
    if ((cal.frame_size.width == 0) != (cal.frame_size.height == 0))
        throw Error(source_name + ": video.frame_width = " + std::to_string(cal.frame_size.width) +
                    " and video.frame_height = " + std::to_string(cal.frame_size.height) +
                    "; expected both (px) or neither");
    cal.grain_diameter = c.real("tank.grain_diameter");
    cal.column_height = c.real("tank.column_height");
    cal.fps = c.real("video.fps");
    const std::vector<double>& m = c.list("masks.rects");
    if (m.size() % 4)
        throw Error(source_name + ": key 'masks.rects' holds " + std::to_string(m.size()) +
                    " numbers; expected x, y, width, height quadruples");
    for (double v : m)
        if (!(v <= 1e6))
            throw Error(source_name + ": key 'masks.rects' holds " + config::format_real(v) +
                        "; expected pixel coordinates and sizes in [0, 1e6]");
    for (std::size_t i = 0; i < m.size(); i += 4)
        cal.masks.emplace_back(static_cast<int>(m[i]), static_cast<int>(m[i + 1]), static_cast<int>(m[i + 2]),
                               static_cast<int>(m[i + 3]));
    ExtractionSettings& s = cal.settings;
    s.background_frames = static_cast<int>(c.integer("segmentation.background_frames"));
    s.method = c.string("segmentation.method");
    if (s.method == "auto") s.method = cal.grain_diameter > 0 ? "gmm" : "ratio";
    if (s.method != "ratio" && !(cal.grain_diameter > 0))
        throw Error(
            source_name + ": segmentation.method = \"" + s.method +
            "\" learns the grains at the bead scale, but tank.grain_diameter is missing or 0; expected "
            "the bead diameter in m (e.g. 0.006)");
    s.closing_beads = c.real("segmentation.closing_beads");
    s.front_max_gap = cal.grain_diameter * c.real("front.max_gap_beads");
    s.smoothing_px = c.real("segmentation.smoothing_px");
    s.column_width_px = static_cast<int>(c.integer("segmentation.column_width_px"));
    s.min_gap_px = static_cast<int>(c.integer("segmentation.min_gap_px"));
    s.min_contrast = c.real("segmentation.min_contrast");
    s.front_min_height = c.real("front.min_height");
    s.release_band = c.real("release.band");
    s.release_sigma = c.real("release.sigma");
    s.release_min_change = c.real("release.min_change");
    s.t0 = c.real("release.t0");
    s.temporal_window = static_cast<int>(c.integer("temporal.window"));
    if (s.temporal_window % 2 == 0)
        throw Error(source_name + ": key 'temporal.window' = " + std::to_string(s.temporal_window) +
                    "; expected 1, 3 or 5 (a centred median needs an odd window)");
    cal.toml_text = c.to_toml();
    return cal;
}

Calibration load_calibration(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error("calibration file '" + path.string() + "' cannot be read (missing or no permission)");
    std::ostringstream buf;
    buf << in.rdbuf();
    return parse_calibration(buf.str(), "calibration file '" + path.string() + "'", overrides);
}

} // namespace granval::vision
