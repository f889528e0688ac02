// granval calibrate: writes CAL.toml from measured point pairs (and optionally chessboard images), checks it
// and reports each map's reprojection RMS. --schema-markdown prints the key reference of docs/calibration.md.
#include "commands.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/calibration_check.hpp"
#include "granval/vision/video_source.hpp"

#include <iostream>
#include <memory>
#include <sstream>

namespace granval::app {
namespace {

std::vector<double> numbers(const std::string& text, std::size_t expect, const std::string& option) {
    std::vector<double> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            out.push_back(std::stod(item));
        } catch (const std::exception&) {
            throw Error(option + " '" + text + "': '" + item + "' is not a number");
        }
    }
    if (out.size() != expect)
        throw Error(option + " '" + text + "': expected " + std::to_string(expect) +
                    " comma-separated numbers");
    return out;
}

// Points as TOML; image points clicked on the recorded frames are undistorted first when there is a lens
// model, since CAL.toml holds undistorted image points.
std::string point_list(const std::vector<std::string>& pts, const std::string& option,
                       const vision::Calibration* lens = nullptr) {
    std::string out = "[";
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto v = numbers(pts[i], 2, option);
        cv::Point2d p(v[0], v[1]);
        if (lens) p = lens->undistort(p);
        out += (i ? ", [" : "[") + config::format_real(p.x) + ", " + config::format_real(p.y) + "]";
    }
    return out + "]";
}

// video.frame_width/height: the size of the frames the points were measured on, from --frame-size WxH or the
// --check clip (both given: they must agree). Empty, with a warning, when neither says.
std::string frame_size_keys(const std::string& frame_size, const std::string& check, double fps) {
    cv::Size size;
    if (!frame_size.empty()) {
        const auto x = frame_size.find('x');
        std::size_t used_w = 0, used_h = 0;
        try {
            size.width = std::stoi(frame_size.substr(0, x), &used_w);
            size.height = std::stoi(frame_size.substr(x + 1), &used_h);
        } catch (const std::exception&) {
            used_w = 0;
        }
        if (x == std::string::npos || used_w != x || used_h != frame_size.size() - x - 1 || size.width <= 0 ||
            size.height <= 0)
            throw Error("calibrate: --frame-size '" + frame_size +
                        "': expected WIDTHxHEIGHT in px, e.g. 1280x800");
    }
    if (!check.empty()) {
        const cv::Size clip = vision::VideoSource(check, fps > 0 ? fps : 1.0).frame_size();
        if (size.area() && clip != size)
            throw Error("calibrate: --frame-size " + frame_size + " but the --check clip '" + check +
                        "' has " + std::to_string(clip.width) + " x " + std::to_string(clip.height) +
                        " px frames");
        size = clip;
    }
    if (!size.area()) {
        std::cerr << "granval: warning: calibrate: the frame size is not recorded (give --check VIDEO or "
                     "--frame-size WxH); extract cannot then refuse a clip of another size\n";
        return "";
    }
    return "frame_width = " + std::to_string(size.width) + "\nframe_height = " + std::to_string(size.height) +
           "\n";
}

} // namespace

void add_calibrate_command(CLI::App& app) {
    struct Args {
        std::string out, chessboard, pattern = "9x6", roi, camera, distortion, frame_size;
        std::vector<std::string> ruler, floor, image_points, tank_points, masks, check;
        double spacing = 0.01, origin_x = 0.0, gate_x = 0.0, gate_width = 0.003, square = 0.01, fps = 0.0;
        double grain_diameter = 0.0, column_height = 0.0;
        int flow_direction = 1;
        bool schema_markdown = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd =
        app.add_subcommand("calibrate", "Write CAL.toml from point pairs (scale + floor, or a homography)");
    cmd->add_option("--out", a->out, "calibration file to write");
    cmd->add_option("--ruler", a->ruler,
                    "image points u,v of ruler ticks along the floor, `--spacing` apart");
    cmd->add_option("--spacing", a->spacing, "m between consecutive ruler points")->capture_default_str();
    cmd->add_option("--floor", a->floor, "two image points u,v on the floor line, the first at --origin-x");
    cmd->add_option("--origin-x", a->origin_x, "tank x (m) of the first floor point")->capture_default_str();
    cmd->add_option("--image-point", a->image_points,
                    "homography: image point u,v (>= 4, repeat the option)");
    cmd->add_option("--tank-point", a->tank_points, "homography: tank point x,y in m, same order");
    cmd->add_option("--chessboard", a->chessboard, "folder of chessboard images for a lens model");
    cmd->add_option("--pattern", a->pattern, "inner corners of the chessboard, e.g. 9x6")
        ->capture_default_str();
    cmd->add_option("--square", a->square, "chessboard square size, m")->capture_default_str();
    cmd->add_option("--gate-x", a->gate_x, "m, x of the column face (gate)");
    cmd->add_option("--gate-width", a->gate_width, "m, gate thickness seen edge-on")->capture_default_str();
    cmd->add_option("--grain-diameter", a->grain_diameter,
                    "m, bead diameter: selects the learned segmentation (docs/vision.md)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--column-height", a->column_height,
                    "m, height of the standing column in the first frame")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--flow-direction", a->flow_direction, "+1 or -1")->check(CLI::IsMember({-1, 1}));
    cmd->add_option("--roi", a->roi, "region analysed: x_min,x_max,y_max in m");
    cmd->add_option("--mask", a->masks, "ignored image region x,y,w,h in px (repeat the option)");
    cmd->add_option("--fps", a->fps, "frame rate (needed for image folders)");
    cmd->add_option("--camera", a->camera,
                    "lens known from elsewhere: fx,fy,cx,cy in px (with --distortion; written to [lens])");
    cmd->add_option("--distortion", a->distortion,
                    "lens known from elsewhere: k1,k2,p1,p2,k3 (OpenCV's order; with --camera)");
    cmd->add_option("--frame-size", a->frame_size,
                    "WIDTHxHEIGHT of the frames the points were measured on (px; --check records it too)");
    cmd->add_option("--check", a->check,
                    "VIDEO: check that the region maps inside its frames; CAL.toml VIDEO: draw that "
                    "calibration on the first frame as a PNG (--out, default CAL.check.png beside CAL)")
        ->expected(1, 2);
    cmd->add_flag("--schema-markdown", a->schema_markdown,
                  "print the CAL.toml key reference (docs/calibration.md)");
    cmd->callback([a, cmd] {
        if (a->schema_markdown) {
            std::cout << vision::calibration_schema().markdown();
            return;
        }
        if (a->check.size() == 2) { // draw an existing calibration
            const vision::Calibration cal = vision::load_calibration(a->check[0]);
            std::filesystem::path png = a->out;
            if (png.empty()) png = std::filesystem::path(a->check[0]).replace_extension(".check.png");
            if (png.extension() != ".png")
                throw Error("calibrate --check: --out '" + png.string() + "' must end in .png");
            vision::write_calibration_check(cal, a->check[1], png);
            std::cout << "calibrate: " << a->check[0] << " drawn on the first frame of " << a->check[1]
                      << " -> " << png.string() << "\n";
            return;
        }
        if (a->out.empty()) throw Error("calibrate: --out CAL.toml is required");
        if (cmd->count("--gate-x") == 0) throw Error("calibrate: --gate-x is required (m, the column face)");
        std::ostringstream t;
        vision::Calibration lens_only; // carries the lens model while the points are written
        if (a->camera.empty() != a->distortion.empty())
            throw Error(
                "calibrate: a known lens needs both --camera fx,fy,cx,cy and --distortion k1,k2,p1,p2,k3");
        if (!a->camera.empty() && !a->chessboard.empty())
            throw Error("calibrate: give the lens either by --chessboard images or by --camera/--distortion");
        if (!a->camera.empty()) {
            const auto k = numbers(a->camera, 4, "--camera");
            if (!(k[0] > 0 && k[1] > 0))
                throw Error("calibrate: --camera '" + a->camera + "': fx and fy must be > 0 px");
            const auto dist = numbers(a->distortion, 5, "--distortion");
            lens_only.lens.enabled = true;
            lens_only.lens.camera = cv::Matx33d(k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
            lens_only.lens.distortion = dist;
            t << "[lens]\ncamera = [" << config::format_real(k[0]) << ", " << config::format_real(k[1])
              << ", " << config::format_real(k[2]) << ", " << config::format_real(k[3])
              << "]\ndistortion = [";
            for (std::size_t i = 0; i < dist.size(); ++i)
                t << (i ? ", " : "") << config::format_real(dist[i]);
            t << "]\n";
        }
        if (!a->chessboard.empty()) {
            const auto dims = a->pattern.find('x');
            if (dims == std::string::npos)
                throw Error("calibrate: --pattern '" + a->pattern + "': expected COLSxROWS");
            const cv::Size pattern(std::stoi(a->pattern.substr(0, dims)),
                                   std::stoi(a->pattern.substr(dims + 1)));
            lens_only.lens =
                vision::lens_from_chessboards(vision::numbered_images(a->chessboard), pattern, a->square);
            const vision::LensModel& lens = lens_only.lens;
            const cv::Matx33d& k = lens.camera;
            t << "[lens]\ncamera = [" << config::format_real(k(0, 0)) << ", " << config::format_real(k(1, 1))
              << ", " << config::format_real(k(0, 2)) << ", " << config::format_real(k(1, 2))
              << "]\ndistortion = [";
            for (std::size_t i = 0; i < lens.distortion.size(); ++i)
                t << (i ? ", " : "") << config::format_real(lens.distortion[i]);
            t << "]\nrms_px = " << config::format_real(lens.rms_px) << "\n";
        }
        const bool homography = !a->image_points.empty();
        if (homography) {
            t << "[calibration]\nmethod = \"homography\"\n[homography]\nimage = "
              << point_list(a->image_points, "--image-point", lens_only.lens.enabled ? &lens_only : nullptr)
              << "\ntank = " << point_list(a->tank_points, "--tank-point") << "\n";
        } else {
            if (a->ruler.empty() || a->floor.empty())
                throw Error(
                    "calibrate: give --ruler and --floor points (scale) or --image-point/--tank-point pairs");
            t << "[calibration]\nmethod = \"scale\"\n[scale]\nruler = "
              << point_list(a->ruler, "--ruler", lens_only.lens.enabled ? &lens_only : nullptr)
              << "\nspacing = " << config::format_real(a->spacing) << "\nfloor = "
              << point_list(a->floor, "--floor", lens_only.lens.enabled ? &lens_only : nullptr)
              << "\norigin_x = " << config::format_real(a->origin_x) << "\n";
        }
        if (!a->roi.empty()) {
            const auto r = numbers(a->roi, 3, "--roi");
            t << "[roi]\nx_min = " << config::format_real(r[0]) << "\nx_max = " << config::format_real(r[1])
              << "\ny_max = " << config::format_real(r[2]) << "\n";
        }
        t << "[tank]\ngate_x = " << config::format_real(a->gate_x)
          << "\ngate_width = " << config::format_real(a->gate_width)
          << "\nflow_direction = " << a->flow_direction << "\n";
        if (a->grain_diameter > 0) t << "grain_diameter = " << config::format_real(a->grain_diameter) << "\n";
        if (a->column_height > 0) t << "column_height = " << config::format_real(a->column_height) << "\n";
        t << "[video]\nfps = " << config::format_real(a->fps) << "\n"
          << frame_size_keys(a->frame_size, a->check.empty() ? std::string() : a->check.front(), a->fps);
        if (!a->masks.empty()) {
            t << "[masks]\nrects = [";
            for (std::size_t i = 0; i < a->masks.size(); ++i) {
                const auto m = numbers(a->masks[i], 4, "--mask");
                for (std::size_t j = 0; j < 4; ++j)
                    t << (i + j ? ", " : "") << config::format_real(m[j]);
            }
            t << "]\n";
        }
        vision::Calibration cal = vision::parse_calibration(t.str(), "calibrate");
        if (!a->check.empty()) {
            vision::VideoSource src(a->check.front(), a->fps > 0 ? a->fps : 1.0);
            cal.check_against_frame(src.frame_size());
        }
        // Record the RMS values computed from the points.
        const std::string key = cal.method == "scale" ? "scale.rms_px" : "homography.rms_px";
        cal = vision::parse_calibration(t.str(), "calibrate",
                                        {key + "=" + config::format_real(cal.reprojection_rms_px)});
        write_text_atomic(a->out, "# Written by granval calibrate\n" + cal.toml_text);
        std::cout << "calibrate: " << cal.method << " map, reprojection RMS " << cal.reprojection_rms_px
                  << " px"
                  << (cal.lens.enabled ? ", lens RMS " + std::to_string(cal.lens.rms_px) + " px" : "")
                  << ", pixel " << cal.pixel_size_at({cal.gate_x, 0.0}) * 1e3 << " mm at the gate -> "
                  << a->out << "\n";
    });
}

} // namespace granval::app
