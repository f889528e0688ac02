// The keys of CAL.toml, the camera calibration (calibration.hpp; docs/calibration.md lists them as
// `granval calibrate --schema-markdown` prints them).
#include "granval/vision/calibration.hpp"

#include <cstdint>
#include <string>

namespace granval::vision {
namespace {

using config::Kind;
using config::Schema;

Schema make_schema() {
    Schema s;
    const std::vector<double> none;
    s.add({.key = "calibration.method",
           .kind = Kind::Choice,
           .doc = "how image pixels map to tank metres",
           .default_value = std::string("scale"),
           .choices = {"scale", "homography"}});
    s.add({.key = "scale.ruler",
           .kind = Kind::PointList,
           .unit = "px",
           .doc = "image points of ruler ticks along the floor, consecutive ticks `spacing` apart (>= 2)",
           .default_value = none});
    s.add({.key = "scale.spacing",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "distance between consecutive ruler points",
           .default_value = 0.01,
           .min = 0.0,
           .min_exclusive = true});
    s.add(
        {.key = "scale.floor",
         .kind = Kind::PointList,
         .unit = "px",
         .doc =
             "two image points on the floor line (y = 0), the first at tank x = origin_x, the second further "
             "along +x",
         .default_value = none});
    s.add({.key = "scale.origin_x",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "tank x of the first floor point",
           .default_value = 0.0});
    s.add({.key = "scale.rms_px",
           .kind = Kind::Real,
           .unit = "px",
           .doc = "reprojection RMS of the ruler points (recorded by granval calibrate; recomputed on load)",
           .default_value = 0.0,
           .min = 0.0});
    s.add({.key = "homography.image",
           .kind = Kind::PointList,
           .unit = "px",
           .doc = "image points (>= 4)",
           .default_value = none});
    s.add({.key = "homography.tank",
           .kind = Kind::PointList,
           .unit = "m",
           .doc = "tank coordinates (x along the floor, y up) of the image points, same order",
           .default_value = none});
    s.add({.key = "homography.rms_px",
           .kind = Kind::Real,
           .unit = "px",
           .doc = "reprojection RMS of the point pairs (recorded; recomputed on load)",
           .default_value = 0.0,
           .min = 0.0});
    s.add({.key = "lens.camera",
           .kind = Kind::RealList,
           .unit = "px",
           .doc = "camera matrix as [fx, fy, cx, cy]; empty: no lens model",
           .default_value = none});
    s.add({.key = "lens.distortion",
           .kind = Kind::RealList,
           .unit = "-",
           .doc = "distortion coefficients [k1, k2, p1, p2, k3...] in OpenCV's order",
           .default_value = none});
    s.add({.key = "lens.rms_px",
           .kind = Kind::Real,
           .unit = "px",
           .doc = "reprojection RMS of cv::calibrateCamera",
           .default_value = 0.0,
           .min = 0.0});
    s.add({.key = "roi.x_min",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "start of the region analysed along the floor",
           .default_value = 0.0});
    s.add({.key = "roi.x_max",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "end of the region analysed along the floor",
           .default_value = 0.3});
    s.add({.key = "roi.y_max",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "top of the region analysed above the floor",
           .default_value = 0.1,
           .min = 0.0,
           .min_exclusive = true});
    s.add({.key = "output.dx",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "spacing of the output x grid; 0: one sample per pixel column",
           .default_value = 0.0,
           .min = 0.0});
    s.add({.key = "tank.gate_x",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "x of the column face (the gate) at release"});
    s.add(
        {.key = "tank.gate_width",
         .kind = Kind::Real,
         .unit = "m",
         .doc =
             "thickness of the gate seen edge-on, on the downstream side of gate_x; its band is not measured "
             "while the gate covers it",
         .default_value = 0.003,
         .min = 0.0,
         .max = 0.05});
    s.add({.key = "tank.flow_direction",
           .kind = Kind::Integer,
           .unit = "-",
           .doc = "+1: grains flow towards +x; -1: towards -x",
           .default_value = std::int64_t{1},
           .min = -1.0,
           .max = 1.0});
    s.add({.key = "tank.grain_diameter",
           .kind = Kind::Real,
           .unit = "m",
           .doc =
               "bead (grain) diameter; sizes the learned segmentation's features, closing and gap rules; 0: "
               "not given (the brightness-ratio segmentation is used)",
           .default_value = 0.0,
           .min = 0.0,
           .max = 0.1});
    s.add({.key = "tank.column_height",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "height of the standing column in the first frame; grains are learned below it, background "
                  "above it; 0: unknown (grains are learned in the lower half of the region analysed)",
           .default_value = 0.0,
           .min = 0.0});
    s.add({.key = "video.synthetic",
           .kind = Kind::Boolean,
           .doc =
               "true for footage rendered by granval render (known truth, not laboratory footage); reports "
               "built from it say so in their heading",
           .default_value = false});
    s.add({.key = "video.fps",
           .kind = Kind::Real,
           .unit = "1/s",
           .doc = "frame rate; 0: from the file (required for image folders)",
           .default_value = 0.0,
           .min = 0.0});
    s.add({.key = "video.frame_width",
           .kind = Kind::Integer,
           .unit = "px",
           .doc = "width of the frames the calibration was made on (written by granval calibrate --check or "
                  "--frame-size); extract refuses a clip of another size; 0: not recorded (a warning)",
           .default_value = std::int64_t{0},
           .min = 0.0,
           .max = 100000.0});
    s.add({.key = "video.frame_height",
           .kind = Kind::Integer,
           .unit = "px",
           .doc = "height of the frames the calibration was made on; 0: not recorded",
           .default_value = std::int64_t{0},
           .min = 0.0,
           .max = 100000.0});
    s.add({.key = "masks.rects",
           .kind = Kind::RealList,
           .unit = "px",
           .doc = "ignored image regions (timestamps, labels) as x, y, width, height quadruples",
           .default_value = none,
           .min = 0.0});
    s.add({.key = "segmentation.background_frames",
           .kind = Kind::Integer,
           .unit = "-",
           .doc = "still frames at the start of the clip, before the release, that form the background model",
           .default_value = std::int64_t{8},
           .min = 2.0,
           .max = 64.0});
    s.add({.key = "segmentation.method",
           .kind = Kind::Choice,
           .doc = "grain/background segmentation: \"ratio\" (brightness ratio to still frames), \"gmm\" or "
                  "\"forest\" (learned from the first frame, needs tank.grain_diameter); \"auto\": gmm when "
                  "tank.grain_diameter is given, ratio otherwise",
           .default_value = std::string("auto"),
           .choices = {"auto", "ratio", "gmm", "forest"}});
    s.add({.key = "segmentation.closing_beads",
           .kind = Kind::Real,
           .unit = "beads",
           .doc = "learned segmentation: diameter of the closing disc joining beads across the gaps between "
                  "them, in bead diameters",
           .default_value = 0.5,
           .min = 0.0,
           .max = 3.0});
    s.add({.key = "segmentation.smoothing_px",
           .kind = Kind::Real,
           .unit = "px",
           .doc = "sigma of the vertical Gaussian smoothing of each column's foreground profile",
           .default_value = 1.0,
           .min = 0.0,
           .max = 10.0});
    s.add({.key = "segmentation.column_width_px",
           .kind = Kind::Integer,
           .unit = "px",
           .doc = "image columns averaged for each output sample",
           .default_value = std::int64_t{1},
           .min = 1.0,
           .max = 31.0});
    s.add(
        {.key = "segmentation.min_gap_px",
         .kind = Kind::Integer,
         .unit = "px",
         .doc =
             "background rows that must follow the surface (shorter gaps, e.g. bubbles, are inside the pile)",
         .default_value = std::int64_t{4},
         .min = 1.0,
         .max = 50.0});
    s.add({.key = "segmentation.min_contrast",
           .kind = Kind::Real,
           .unit = "-",
           .doc = "least |1 - grain/background| brightness ratio for grains to count as found",
           .default_value = 0.08,
           .min = 0.0,
           .max = 1.0,
           .min_exclusive = true});
    s.add({.key = "front.min_height",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "the front is the farthest point of the connected pile higher than this",
           .default_value = 0.002,
           .min = 0.0,
           .min_exclusive = true});
    s.add({.key = "front.max_gap_beads",
           .kind = Kind::Real,
           .unit = "beads",
           .doc = "gaps in the profile (samples at or below front.min_height) shorter than this many bead "
                  "diameters do not end the pile; used when tank.grain_diameter is given",
           .default_value = 2.0,
           .min = 0.0,
           .max = 20.0});
    s.add({.key = "release.band",
           .kind = Kind::Real,
           .unit = "m",
           .doc = "half-width of the band around the gate watched for the release",
           .default_value = 0.012,
           .min = 0.0,
           .min_exclusive = true});
    s.add({.key = "release.sigma",
           .kind = Kind::Real,
           .unit = "-",
           .doc = "the release is a change above the still baseline by this many baseline deviations",
           .default_value = 8.0,
           .min = 0.0,
           .min_exclusive = true});
    s.add({.key = "release.min_change",
           .kind = Kind::Real,
           .unit = "-",
           .doc = "least fraction of the band's pixels changing between frames counted as the release",
           .default_value = 0.002,
           .min = 0.0,
           .max = 1.0});
    s.add({.key = "release.t0",
           .kind = Kind::Real,
           .unit = "s",
           .doc = "release time in video time (negative: before the first frame); not given (nan): detected",
           .default_value = std::numeric_limits<double>::quiet_NaN()});
    s.add({.key = "temporal.window",
           .kind = Kind::Integer,
           .unit = "frames",
           .doc = "centred temporal median over 1 (none), 3 or 5 frames",
           .default_value = std::int64_t{3},
           .min = 1.0,
           .max = 5.0});
    return s;
}

} // namespace

const config::Schema& calibration_schema() {
    static const Schema schema = make_schema();
    return schema;
}

} // namespace granval::vision
