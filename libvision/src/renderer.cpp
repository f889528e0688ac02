#include "granval/vision/renderer.hpp"

#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"
#include "granval/vision/bead_renderer.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/front_release.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

namespace granval::vision {
namespace {

using config::format_real;

double hash01(std::int64_t a, std::int64_t b, std::uint32_t seed) {
    auto h = static_cast<std::uint32_t>(a * 73856093LL) ^ static_cast<std::uint32_t>(b * 19349663LL) ^
             (seed * 83492791u);
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return (h & 0xffffffu) / 16777216.0;
}

double clamp01(double v) {
    return std::clamp(v, 0.0, 1.0);
}

// h on a regular grid at one time, interpolated from the series in x and t.
struct Profile {
    double x0 = 0, dx = 1;
    std::vector<double> h;
    [[nodiscard]] double at(double x) const {
        const double f = (x - x0) / dx;
        if (f <= 0) return h.front();
        if (f >= static_cast<double>(h.size() - 1)) return h.back();
        const auto i = static_cast<std::size_t>(f);
        const double w = f - static_cast<double>(i);
        return h[i] * (1 - w) + h[i + 1] * w;
    }
    [[nodiscard]] double slope(double x) const { return (at(x + dx) - at(x - dx)) / (2 * dx); }
};

Profile profile_at(const ProfileSeries& s, double t, double x0, double dx, std::size_t n) {
    Profile p;
    p.x0 = x0;
    p.dx = dx;
    p.h.resize(n);
    t = std::clamp(t, s.t.front(), s.t.back());
    std::size_t it = static_cast<std::size_t>(std::upper_bound(s.t.begin(), s.t.end(), t) - s.t.begin());
    it = std::clamp<std::size_t>(it, 1, std::max<std::size_t>(1, s.nt() - 1));
    const std::size_t i0 = s.nt() > 1 ? it - 1 : 0, i1 = s.nt() > 1 ? it : 0;
    const double wt = s.nt() > 1 ? (t - s.t[i0]) / (s.t[i1] - s.t[i0]) : 0.0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = x0 + static_cast<double>(i) * dx;
        while (k + 2 < s.nx() && s.x[k + 1] < x)
            ++k;
        const double wx = s.nx() > 1 ? std::clamp((x - s.x[k]) / (s.x[k + 1] - s.x[k]), 0.0, 1.0) : 0.0;
        auto row = [&](std::size_t r) {
            const double a = s.h_at(r, k), b = s.h_at(r, std::min(k + 1, s.nx() - 1));
            const double v = a * (1 - wx) + b * wx;
            return std::isfinite(v) ? v : 0.0;
        };
        p.h[i] = row(i0) * (1 - wt) + row(i1) * wt;
    }
    return p;
}

std::string point_list(const std::vector<cv::Point2d>& pts) {
    std::string out = "[";
    for (std::size_t i = 0; i < pts.size(); ++i)
        out += (i ? ", [" : "[") + format_real(pts[i].x) + ", " + format_real(pts[i].y) + "]";
    return out + "]";
}

cv::Point2d apply(const cv::Matx33d& m, cv::Point2d p) {
    const cv::Vec3d q = m * cv::Vec3d(p.x, p.y, 1);
    return {q[0] / q[2], q[1] / q[2]};
}

// Everything one bead-mode sub-frame needs: pixel -> tank maps, the scale, the scene's geometry, the beads.
struct BeadFrameView {
    const cv::Mat &X, &Y;
    double s, bead_d, rx0, rdx, x_left, x_right, wall_x, gate_x, gate_lo, gate_hi, gate_bottom, front, t;
    int dir;
    const RenderOptions& o;
    const std::vector<double>& env; // bead envelope on the render grid rx0 + i rdx
    const BeadIndex& index;
    [[nodiscard]] double env_at(double x) const {
        const double f = (x - rx0) / rdx;
        if (f <= 0 || f >= static_cast<double>(env.size() - 1)) return 0.0;
        const auto i = static_cast<std::size_t>(f);
        const double w = f - static_cast<double>(i);
        return env[i] * (1 - w) + env[i + 1] * w;
    }
};

// One sub-frame of bead footage (linear grey levels, BGR float).
void draw_bead_frame(const BeadFrameView& f, cv::Mat& img) {
    const RenderOptions& o = f.o;
    const double s = f.s, d = f.bead_d;
    // Bubbles rising through the water from the column after the release, deterministic per seed.
    struct Bubble {
        double x, y, r;
    };
    std::vector<Bubble> bubbles;
    if (o.water && f.t > 0)
        for (int b = 0; b < 12; ++b) {
            const double start = 0.16 * hash01(b, 1, o.seed); // s after the release
            if (f.t < start) continue;
            const double x = f.gate_x - f.dir * (0.2 + 1.4 * hash01(b, 2, o.seed)) * 0.05 +
                             0.004 * std::sin(30 * (f.t - start) + b);
            const double y = 0.01 + 0.25 * (f.t - start) + 0.02 * hash01(b, 3, o.seed);
            if (y < o.water_depth - 0.003)
                bubbles.push_back({x, y, (0.12 + 0.15 * hash01(b, 4, o.seed)) * d});
        }
    const auto frame_seed = static_cast<std::uint32_t>(std::lround(f.t * 1e4)) * 2654435761u + o.seed;
#pragma omp parallel for schedule(static)
    for (int v = 0; v < img.rows; ++v) {
        for (int u = 0; u < img.cols; ++u) {
            const double x = f.X.at<double>(v, u), y = f.Y.at<double>(v, u);
            const double light =
                0.9 + 0.12 * (f.x_right - x) / (f.x_right - f.x_left) + 0.25 * std::min(y, 0.2);
            const double pattern = 1.0 + 0.02 * (hash01(u / 3, v / 3, o.seed) - 0.5);
            cv::Vec3d c = cv::Vec3d(205, 200, 192) * (light * pattern);
            const double h = f.env_at(x);
            if (o.reflection) {
                // The back glass: the room as faint broad bands, and a faint ghost of the pile above it.
                c *= 1.0 + 0.05 * std::sin(x * 31 + 2.0) * std::sin(y * 23 + 1.0);
                const double ghost = f.env_at(x + f.dir * 0.8 * d) + 0.3 * d;
                if (y > h) c *= 1.0 - 0.05 * clamp01(0.5 + (ghost - y) * s / 3.0);
            }
            cv::Vec3d tint(1, 1, 1);
            if (o.water) {
                const double wcov = clamp01(0.5 + (o.water_depth - y) * s);
                tint = cv::Vec3d(1, 1, 1) * (1 - wcov) + cv::Vec3d(0.9, 0.84, 0.7) * wcov;
                c = c.mul(tint);
                c *= 1.0 - 0.4 * clamp01(1.0 - std::abs(y - o.water_depth) * s / 1.5);
                for (const Bubble& b : bubbles) {
                    const double q = std::hypot(x - b.x, y - b.y) / b.r;
                    if (q < 1.2 && y > h + b.r) c *= q > 0.75 ? 0.75 : 1.12;
                }
            }
            // A cloud of fine grains suspended near the front (under water, or with --cloud).
            if ((o.water || o.cloud) && f.t > 0 && std::isfinite(f.front) && y > h) {
                const double strength = std::exp(-f.t / 0.4);
                const double density =
                    strength * std::exp(-(y - h) / (1.2 * d)) * std::exp(-std::abs(x - f.front) / (4 * d));
                c *= 1.0 - 0.15 * density;
                if (hash01(u, v, frame_seed) < 0.03 * density) c *= 0.7;
            }
            // Dark gaps between the beads (the shadowed beads behind): below the envelope by a pixel and
            // enclosed by beads on both sides (the notches of a column face show the wall).
            const double side = std::min(f.env_at(x - 0.6 * d), f.env_at(x + 0.6 * d));
            const double gap = clamp01((std::min(h, side) - y) * s - 0.5);
            if (gap > 0) c = c * (1 - gap) + cv::Vec3d(38, 40, 44).mul(tint) * gap;
            double depth = 0;
            if (const Bead* b = f.index.covering(x, y, depth); b && depth > -1.0 / s) {
                const double cov = clamp01(0.5 + depth * s);
                const double ux = (x - b->x) / b->r, uy = (y - b->y) / b->r;
                const double q2 = std::min(1.0, ux * ux + uy * uy);
                const double nz = std::sqrt(1 - q2);
                // Lit from the upper left, a dark rim, a highlight, speckle that turns with the bead.
                const double lit = 0.35 + 0.55 * nz + 0.25 * (-0.5 * ux + 0.8 * uy);
                const double cs = std::cos(b->spin), sn = std::sin(b->spin);
                const double ru = cs * ux - sn * uy, rv = sn * ux + cs * uy;
                const double speckle =
                    0.85 + 0.3 * hash01(static_cast<std::int64_t>(std::floor(ru * 4 + 8)),
                                        static_cast<std::int64_t>(std::floor(rv * 4 + 8)), b->id);
                const double spot = 70 * std::exp(-(std::pow(ux + 0.35, 2) + std::pow(uy - 0.4, 2)) / 0.03);
                const cv::Vec3d bead =
                    (cv::Vec3d(150, 156, 162) * (b->shade * lit * speckle) + cv::Vec3d(1, 1, 1) * spot)
                        .mul(tint);
                c = c * (1 - cov) + bead * cov;
            }
            // The end wall behind the column.
            const double ecov = clamp01(0.5 + (f.wall_x - x) * f.dir * s);
            if (ecov > 0) c = c * (1 - ecov) + cv::Vec3d(70, 72, 75) * ecov;
            // The gate: a beige plate, its lower edge rising after the release, darker edges.
            const double gx = std::min(x - f.gate_lo, f.gate_hi - x) * s;
            const double gcov = clamp01(0.5 + gx) * clamp01(0.5 + (y - f.gate_bottom) * s);
            if (gcov > 0) {
                const cv::Vec3d plate = gx < 1.5 ? cv::Vec3d(120, 130, 140) : cv::Vec3d(150, 190, 210);
                c = c * (1 - gcov) + plate * gcov;
            }
            // Floor: a bright edge line, then the pile's reflection and a ruler.
            const double fcov = clamp01(0.5 - y * s);
            if (fcov > 0) {
                cv::Vec3d fl(105, 108, 112);
                if (y * s > -1.5) {
                    fl = cv::Vec3d(245, 245, 240);
                } else if (o.reflection) {
                    const double rr = clamp01(0.5 + (h + y) * s) * 0.5 * std::exp(y / 0.004);
                    fl = fl * (1 - rr) + cv::Vec3d(50, 60, 70) * rr;
                }
                if (y < -0.007 && y > -0.013) {
                    fl = cv::Vec3d(215, 215, 210);
                    const double cm = std::abs(x - std::round(x / 0.01) * 0.01) * s;
                    if (cm < 0.7 && y > -0.0125) fl = cv::Vec3d(35, 35, 35);
                }
                c = c * (1 - fcov) + fl * fcov;
            }
            img.at<cv::Vec3f>(v, u) =
                cv::Vec3f(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
        }
    }
}

} // namespace

RenderResult render_footage(const ProfileSeries& series, const RenderOptions& o,
                            const std::filesystem::path& out_dir) {
    series.validate("profile series to render");
    if (o.width < 64 || o.height < 48)
        throw Error("render: frame " + std::to_string(o.width) + " x " + std::to_string(o.height) +
                    " px is too small; expected >= 64 x 48");
    if (!(o.fps > 0)) throw Error("render: fps = " + format_real(o.fps) + "; expected > 0");
    ensure_writable_directory(out_dir);
    const int dir = series.flow_direction;
    // Column extent from the first profile: the back wall is the upstream end of the grains.
    double wall_x = series.gate_x;
    for (std::size_t i = 0; i < series.nx(); ++i)
        if (series.h_at(0, i) > 0) {
            if (dir > 0)
                wall_x = std::min(wall_x, series.x[i]);
            else
                wall_x = std::max(wall_x, series.x[i]);
        }
    if (std::isfinite(series.column_length)) wall_x = series.gate_x - dir * series.column_length;
    double h_max = 0;
    for (double v : series.h)
        if (std::isfinite(v)) h_max = std::max(h_max, v);
    if (!(h_max > 0)) throw Error("render: the profile series holds no grains (every h is 0 or NaN)");

    const double x_left = std::isfinite(o.x_left) ? o.x_left : (dir > 0 ? wall_x - 0.01 : series.x.front());
    const double x_right = std::isfinite(o.x_right) ? o.x_right : (dir > 0 ? series.x.back() : wall_x + 0.01);
    const double s = o.width / (x_right - x_left); // px per m
    const double v_floor = o.height * (1.0 - o.floor_strip);
    // Tank (m) -> image (px), pixel centres at integer coordinates; then the keystone tilt.
    const cv::Matx33d base(s, 0, -x_left * s - 0.5, 0, -s, v_floor, 0, 0, 1);
    cv::Matx33d tilt = cv::Matx33d::eye();
    if (o.tilt != 0) {
        const float w = static_cast<float>(o.width), hgt = static_cast<float>(o.height),
                    k = static_cast<float>(o.tilt);
        const std::vector<cv::Point2f> src{{0, 0}, {w, 0}, {w, hgt}, {0, hgt}};
        const std::vector<cv::Point2f> dst{{k, 0.3f * k}, {w - k, 0}, {w, hgt}, {0, hgt - 0.5f * k}};
        tilt = cv::Matx33d(cv::getPerspectiveTransform(src, dst));
    }
    const cv::Matx33d tank_to_image = tilt * base;
    const cv::Matx33d image_to_tank = tank_to_image.inv();

    // Keep the region analysed inside the frame after tilt and lens distortion (k1 r^2 at the corners).
    const double margin = (std::abs(o.tilt) + 3.0 + std::abs(o.lens_k1) * 0.6 * o.width) / s;
    const double y_top_visible = v_floor / s;
    const double t_end = o.duration >= 0 ? std::min(o.duration, series.t.back()) : series.t.back();
    const double y_max = std::min(y_top_visible - margin, 1.25 * h_max + 0.005);
    const double roi_near = wall_x + dir * 1.0 / s;
    const double roi_far = dir > 0 ? x_right - margin : x_left + margin;
    const double roi_x_min = std::min(roi_near, roi_far), roi_x_max = std::max(roi_near, roi_far);

    const bool beads = o.grains_px > 0;
    const bool cut = o.start_after >= 0;
    if (cut && !(o.start_after < t_end))
        throw Error("render: --start-after " + format_real(o.start_after) +
                    " s is not before the end of the series (" + format_real(t_end) + " s)");
    if (beads && !(o.exposure >= 0 && o.exposure <= 1))
        throw Error("render: exposure " + format_real(o.exposure) +
                    " is not a fraction of a frame in [0, 1]");
    if (beads && o.grains_px < 3)
        throw Error("render: --grains " + format_real(o.grains_px) + " px is too small; expected >= 3 px");
    const double t0 = cut ? -o.start_after : (o.still_frames - 1 + o.release_phase) / o.fps;
    const int frames = cut ? static_cast<int>(std::floor((t_end - o.start_after) * o.fps)) + 1
                           : o.still_frames + static_cast<int>(std::floor(t_end * o.fps));
    const double gate_lo = std::min(series.gate_x, series.gate_x + dir * o.gate_width);
    const double gate_hi = std::max(series.gate_x, series.gate_x + dir * o.gate_width);

    // Pixel -> tank coordinates, once; through the lens (recorded pixel -> undistorted pixel) if there is
    // one.
    const double focal = o.width;
    const cv::Matx33d camera(focal, 0, 0.5 * (o.width - 1), 0, focal, 0.5 * (o.height - 1), 0, 0, 1);
    const std::vector<double> distortion{o.lens_k1, 0.0, 0.0, 0.0, 0.0};
    std::vector<cv::Point2d> recorded, undistorted;
    for (int v = 0; v < o.height; ++v)
        for (int u = 0; u < o.width; ++u)
            recorded.emplace_back(u, v);
    if (o.lens_k1 != 0)
        cv::undistortPoints(recorded, undistorted, cv::Mat(camera), distortion, cv::noArray(),
                            cv::Mat(camera));
    else
        undistorted = recorded;
    cv::Mat X(o.height, o.width, CV_64F), Y(o.height, o.width, CV_64F);
    for (int v = 0; v < o.height; ++v)
        for (int u = 0; u < o.width; ++u) {
            const cv::Point2d p =
                apply(image_to_tank, undistorted[static_cast<std::size_t>(v * o.width + u)]);
            X.at<double>(v, u) = p.x;
            Y.at<double>(v, u) = p.y;
        }

    RenderResult res;
    res.frames = frames;
    res.t0 = t0;
    res.pixel_size = 1.0 / s;
    const std::string ext = o.codec == "mjpg" ? ".avi" : o.codec == "h264" ? ".mp4" : "";
    if (o.codec != "mjpg" && o.codec != "h264" && o.codec != "png")
        throw Error("render: codec '" + o.codec + "' is unknown; expected mjpg, h264 or png");
    res.video = out_dir / (o.name + ext);
    cv::VideoWriter writer;
    if (o.codec == "png") {
        std::filesystem::create_directories(res.video);
    } else {
        const int fourcc = o.codec == "mjpg" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                             : cv::VideoWriter::fourcc('a', 'v', 'c', '1');
        std::vector<int> params;
        if (o.codec == "mjpg") params = {cv::VIDEOWRITER_PROP_QUALITY, o.quality};
        // OpenCV's own MJPEG writer honours the JPEG quality; H.264 goes through FFmpeg (libx264).
        const int api = o.codec == "mjpg" ? cv::CAP_OPENCV_MJPEG : cv::CAP_FFMPEG;
        if (!writer.open(res.video.string(), api, fourcc, o.fps, {o.width, o.height}, params))
            throw Error("render: cannot write '" + res.video.string() + "' with codec " + o.codec +
                        " (OpenCV's FFmpeg backend lacks the encoder?)");
    }

    // Truth on a grid of half pixels over the region analysed.
    ProfileSeries truth;
    truth.source = "simulation";
    truth.gate_x = series.gate_x;
    truth.flow_direction = dir;
    truth.t0 = t0;
    truth.column_height = series.column_height;
    truth.column_length = series.column_length;
    const double tdx = 0.5 / s;
    for (double x = roi_x_min; x <= roi_x_max + 1e-12; x += tdx)
        truth.x.push_back(x);

    const double rdx = 0.25 / s; // render grid: quarter pixels
    const auto rn = static_cast<std::size_t>(std::ceil((x_right - x_left + 0.04) / rdx)) + 1;
    const double rx0 = x_left - 0.02;
    cv::RNG rng(o.seed);
    cv::Mat img(o.height, o.width, CV_32FC3), noise(o.height, o.width, CV_32FC3), out8;
    const double gate_clear = (h_max + 0.01) / o.gate_speed;
    cv::Rect stamp;
    // Bead mode: the beads of each sub-frame, their envelope on the render grid and on the truth grid.
    const double bead_d = o.grains_px / s;
    // Bead footage: the front where the deposit is more than one bead thick, so that single beads rolling
    // ahead of it do not count (docs/vision.md, front.min_height in bead terms).
    const double front_min_height = beads ? 1.2 * bead_d : o.front_min_height;
    BeadPacking packing;
    packing.diameter = bead_d;
    packing.flow_direction = dir;
    packing.wall_x = wall_x;
    packing.seed = o.seed;
    ParticleFrames particles;
    if (beads && !o.particles.empty()) particles = read_particle_frames(o.particles, o.particle_set);
    const int sub_frames =
        beads ? std::clamp(static_cast<int>(std::ceil(o.exposure / o.fps / 0.0015)), 1, 10) : 1;
    std::vector<Bead> bead_list;
    std::vector<double> env, truth_env, truth_sum;
    cv::Mat sub_img(o.height, o.width, CV_32FC3);
    const double front_start = [&] {
        const Profile p0 = profile_at(series, 0.0, rx0, rdx, rn);
        std::vector<double> xs(rn);
        for (std::size_t i = 0; i < rn; ++i)
            xs[i] = rx0 + static_cast<double>(i) * rdx;
        return front_position(xs, p0.h.data(), 0.0005, dir);
    }();
    for (int k = 0; k < frames; ++k) {
        const double t = k / o.fps - t0;
        if (beads) {
            img.setTo(cv::Scalar::all(0));
            truth_sum.assign(truth.nx(), 0.0);
            for (int j = 0; j < sub_frames; ++j) {
                const double ts = t + o.exposure / o.fps * ((j + 0.5) / sub_frames - 0.5);
                const Profile prof = profile_at(series, ts, rx0, rdx, rn);
                std::vector<double> xs(rn);
                for (std::size_t i = 0; i < rn; ++i)
                    xs[i] = rx0 + static_cast<double>(i) * rdx;
                const double front = front_position(xs, prof.h.data(), 0.0005, dir);
                const double moved = std::isfinite(front) && std::isfinite(front_start)
                                         ? std::max(0.0, (front - front_start) * dir)
                                         : 0.0;
                if (!o.particles.empty())
                    beads_from_particles(particles, std::max(ts, 0.0), packing, bead_list);
                else
                    beads_under_profile([&](double x) { return prof.at(x); }, x_left, x_right, 0.5 * moved,
                                        ts <= 0 ? series.gate_x : std::numeric_limits<double>::quiet_NaN(),
                                        std::isfinite(series.column_height) ? series.column_height : h_max,
                                        packing, bead_list);
                if (ts > 0) rolling_beads(front, moved, o.rolling_beads, packing, bead_list);
                bead_envelope(bead_list, rx0, rdx, rn, env);
                bead_envelope(bead_list, truth.x.front(), tdx, truth.nx(), truth_env);
                for (std::size_t i = 0; i < truth.nx(); ++i)
                    truth_sum[i] += truth_env[i] / sub_frames;
                const BeadIndex index(bead_list, bead_d);
                draw_bead_frame(
                    BeadFrameView{X, Y, s, bead_d, rx0, rdx, x_left, x_right, wall_x, series.gate_x, gate_lo,
                                  gate_hi, ts > 0 ? o.gate_speed * ts : 0.0, front, ts, dir, o, env, index},
                    sub_img);
                img += sub_img / sub_frames;
            }
        } else {
            const Profile prof = profile_at(series, t, rx0, rdx, rn);
            const Profile prev = profile_at(series, t - 1.0 / o.fps, rx0, rdx, rn);
            const double gate_bottom = t > 0 ? o.gate_speed * t : 0.0;
            const double front = front_position(
                [&] {
                    std::vector<double> xs(rn);
                    for (std::size_t i = 0; i < rn; ++i)
                        xs[i] = rx0 + static_cast<double>(i) * rdx;
                    return xs;
                }(),
                prof.h.data(), 0.0005, dir);
            const double cloud_strength =
                o.cloud && t > 0 ? std::max(0.0, 1.0 - t / (0.7 * series.t.back())) : 0.0;
            const std::uint32_t frame_seed = o.seed * 7919u + static_cast<std::uint32_t>(k);
#pragma omp parallel for schedule(static)
            for (int v = 0; v < o.height; ++v) {
                for (int u = 0; u < o.width; ++u) {
                    const double x = X.at<double>(v, u), y = Y.at<double>(v, u);
                    // Back wall: a lighting gradient (brighter towards the upper left), a faint fixed
                    // pattern.
                    const double light =
                        0.9 + 0.12 * (x_right - x) / (x_right - x_left) + 0.25 * std::min(y, 0.2) -
                        0.04 * std::pow((x - 0.5 * (x_left + x_right)) / (x_right - x_left), 2);
                    const double pattern = 1.0 + 0.015 * (hash01(u / 3, v / 3, o.seed) - 0.5);
                    cv::Vec3d c = cv::Vec3d(205, 200, 192) * (light * pattern);
                    cv::Vec3d tint(1, 1, 1);
                    if (o.water) {
                        const double wcov = clamp01(0.5 + (o.water_depth - y) * s);
                        tint = cv::Vec3d(1, 1, 1) * (1 - wcov) + cv::Vec3d(0.9, 0.84, 0.7) * wcov;
                        c = c.mul(tint);
                        const double meniscus = clamp01(1.0 - std::abs(y - o.water_depth) * s / 1.5);
                        c *= 1.0 - 0.4 * meniscus;
                    }
                    const double hx = prof.at(x);
                    const double above = y - hx;
                    // A dilute cloud over the moving part of the pile: haze and scattered grains.
                    if (cloud_strength > 0 && (x - series.gate_x) * dir > -0.02 &&
                        (front - x) * dir > -0.005 && above > 0) {
                        const double moving = std::min(1.0, std::abs(hx - prev.at(x)) * s * 0.5 + 0.3);
                        const double density = cloud_strength * moving * std::exp(-above / 0.004);
                        c *= 1.0 - 0.22 * density;
                        if (above * s > 2.0 && hash01(u, v, frame_seed) < 0.05 * density) c *= 0.55;
                    }
                    // Grains: anti-aliased by the distance to the surface along its normal.
                    const double sl = prof.slope(x);
                    const double cov = clamp01(0.5 - above * s / std::sqrt(1 + sl * sl));
                    if (cov > 0) {
                        const double cell = std::max(0.0003, 1.0 / s);
                        const double tex =
                            0.8 + 0.4 * hash01(static_cast<std::int64_t>(std::floor(x / cell)),
                                               static_cast<std::int64_t>(std::floor(y / cell)), o.seed + 17);
                        const double mottle = 1.0 + 0.08 * std::sin(x * 700 + 3 * std::sin(y * 500));
                        const cv::Vec3d grain = cv::Vec3d(62, 78, 92).mul(tint) * (light * tex * mottle);
                        c = c * (1 - cov) + grain * cov;
                    }
                    // The tank's end wall behind the column.
                    const double ecov = clamp01(0.5 + (wall_x - x) * dir * s);
                    if (ecov > 0) c = c * (1 - ecov) + cv::Vec3d(70, 72, 75) * ecov;
                    // The gate: a dark plate seen edge-on, its lower edge rising after the release.
                    const double gcov = clamp01(0.5 + std::min(x - gate_lo, gate_hi - x) * s) *
                                        clamp01(0.5 + (y - gate_bottom) * s);
                    if (gcov > 0) c = c * (1 - gcov) + cv::Vec3d(48, 46, 44) * gcov;
                    // Floor: its edge, the pile's reflection just below it, a ruler further down.
                    const double fcov = clamp01(0.5 - y * s);
                    if (fcov > 0) {
                        cv::Vec3d f(105, 108, 112);
                        if (o.reflection) {
                            const double r = clamp01(0.5 + (prof.at(x) + y) * s) * 0.55 * std::exp(y / 0.004);
                            f = f * (1 - r) + cv::Vec3d(50, 60, 70) * r;
                        }
                        if (y < -0.007 && y > -0.013) {
                            f = cv::Vec3d(215, 215, 210);
                            const double cm = std::abs(x - std::round(x / 0.01) * 0.01) * s;
                            const double half =
                                std::abs(x - 0.005 - std::round((x - 0.005) / 0.01) * 0.01) * s;
                            if ((cm < 0.7 && y > -0.0125) || (half < 0.6 && y > -0.0100))
                                f = cv::Vec3d(35, 35, 35);
                        }
                        c = c * (1 - fcov) + f * fcov;
                    }
                    img.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(c[0]), static_cast<float>(c[1]),
                                                        static_cast<float>(c[2]));
                }
            }
        }
        if (o.blur > 0) cv::GaussianBlur(img, img, {0, 0}, o.blur);
        if (o.noise > 0) {
            rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise);
            img += noise;
        }
        img.convertTo(out8, CV_8UC3);
        if (o.timestamp) {
            char text[64];
            std::snprintf(text, sizeof text, "%08.4f s  #%05d", k / o.fps, k);
            int base_line = 0;
            const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_PLAIN, 1.0, 1, &base_line);
            stamp = cv::Rect(4, 4, ts.width + 6, ts.height + base_line + 6);
            cv::rectangle(out8, stamp, {0, 0, 0}, cv::FILLED);
            cv::putText(out8, text, {7, 7 + ts.height}, cv::FONT_HERSHEY_PLAIN, 1.0, {255, 255, 255}, 1);
        }
        if (o.codec == "png") {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%05d.png", k);
            if (!cv::imwrite((res.video / name).string(), out8))
                throw Error("render: cannot write '" + (res.video / name).string() + "'");
        } else {
            writer.write(out8);
        }
        truth.t.push_back(k / o.fps - t0);
        if (beads) {
            truth.h.insert(truth.h.end(), truth_sum.begin(), truth_sum.end());
        } else {
            const Profile prof = profile_at(series, t, rx0, rdx, rn);
            for (double x : truth.x)
                truth.h.push_back(prof.at(x));
        }
        truth.front.push_back(front_position(
            truth.x, truth.h.data() + static_cast<std::size_t>(k) * truth.nx(), front_min_height, dir));
    }
    writer.release();

    // CAL.toml: what a user would measure on this footage.
    std::ostringstream cal;
    if (o.tilt == 0) {
        std::vector<cv::Point2d> ruler, floor;
        const double x_a = std::ceil(roi_x_min / 0.05) * 0.05;
        for (double x = x_a; x <= roi_x_max; x += 0.05)
            ruler.push_back(apply(tank_to_image, {x, 0.0}));
        floor = {apply(tank_to_image, {x_a, 0.0}), apply(tank_to_image, {x_a + 0.1, 0.0})};
        cal << "[calibration]\nmethod = \"scale\"\n\n[scale]\nruler = " << point_list(ruler)
            << "\nspacing = 0.05\nfloor = " << point_list(floor) << "\norigin_x = " << format_real(x_a)
            << "\n";
    } else {
        const std::vector<cv::Point2d> tank{
            {roi_x_min, 0}, {roi_x_max, 0}, {roi_x_max, y_max}, {roi_x_min, y_max}};
        std::vector<cv::Point2d> image;
        for (const auto& p : tank)
            image.push_back(apply(tank_to_image, p));
        cal << "[calibration]\nmethod = \"homography\"\n\n[homography]\nimage = " << point_list(image)
            << "\ntank = " << point_list(tank) << "\n";
    }
    if (o.lens_k1 != 0)
        cal << "\n[lens]\ncamera = [" << format_real(focal) << ", " << format_real(focal) << ", "
            << format_real(camera(0, 2)) << ", " << format_real(camera(1, 2)) << "]\ndistortion = ["
            << format_real(o.lens_k1) << ", 0.0, 0.0, 0.0, 0.0]\n";
    cal << "\n[roi]\nx_min = " << format_real(roi_x_min) << "\nx_max = " << format_real(roi_x_max)
        << "\ny_max = " << format_real(y_max) << "\n\n[tank]\ngate_x = " << format_real(series.gate_x)
        << "\ngate_width = " << format_real(o.gate_width) << "\nflow_direction = " << dir
        << (beads ? "\ngrain_diameter = " + format_real(bead_d) + "\ncolumn_height = " +
                        format_real(std::isfinite(series.column_height) ? series.column_height : h_max)
                  : std::string())
        << "\n\n[video]\nfps = " << format_real(o.fps) << "\nframe_width = " << o.width
        << "\nframe_height = " << o.height << "\nsynthetic = true"
        << "\n\n[front]\nmin_height = " << format_real(front_min_height) << "\n";
    if (beads) cal << "\n[segmentation]\nmethod = \"gmm\"\nbackground_frames = 2\n";
    if (o.timestamp)
        cal << "\n[masks]\nrects = [" << stamp.x << ", " << stamp.y << ", " << stamp.width << ", "
            << stamp.height << "]\n";
    res.calibration = out_dir / "CAL.toml";
    parse_calibration(cal.str(), "rendered calibration"); // refuses what extract would refuse
    // Only what was measured: the thresholds stay at the defaults of the extracting build.
    write_text_atomic(res.calibration, "# Calibration of the synthetic clip " +
                                           res.video.filename().string() +
                                           " (written by granval render; keys not given take their defaults, "
                                           "docs/calibration.md)\n" +
                                           cal.str());

    std::ostringstream opts;
    opts << "size=" << o.width << "x" << o.height << " fps=" << o.fps << " still_frames=" << o.still_frames
         << " water=" << o.water << " noise=" << o.noise << " blur=" << o.blur << " tilt=" << o.tilt
         << " lens_k1=" << o.lens_k1 << " reflection=" << o.reflection << " cloud=" << o.cloud
         << " codec=" << o.codec << " quality=" << o.quality << " gate_speed=" << o.gate_speed
         << " seed=" << o.seed;
    if (beads)
        opts << " grains_px=" << o.grains_px << " exposure=" << o.exposure << " sub_frames=" << sub_frames
             << " rolling_beads=" << o.rolling_beads << " start_after=" << o.start_after
             << " particles=" << (o.particles.empty() ? "none" : o.particles.filename().string());
    truth.provenance["truth_of"] = res.video.filename().string();
    truth.provenance["render_options"] = opts.str();
    truth.provenance["pixel_size_m"] = format_real(1.0 / s);
    truth.provenance["fps"] = format_real(o.fps);
    truth.provenance["gate_clear_t"] = format_real(gate_clear);
    truth.provenance["gate_width_m"] = format_real(o.gate_width);
    truth.provenance["front_min_height_m"] = format_real(front_min_height);
    if (beads) {
        truth.provenance["grain_diameter_m"] = format_real(bead_d);
        truth.provenance["truth_definition"] = "upper envelope of the beads drawn, averaged over the " +
                                               std::to_string(sub_frames) + " sub-frames of the exposure";
    }
    for (const auto& [key, value] : series.provenance)
        truth.provenance["profiles." + key] = value;
    res.truth = out_dir / "truth.h5";
    write_profile_series(res.truth, truth);
    return res;
}

} // namespace granval::vision
