#include "granval/vision/extractor.hpp"

#include "granval/core/error.hpp"
#include "granval/vision/background_model.hpp"
#include "granval/vision/learned_segmentation.hpp"
#include "granval/vision/overlay_writer.hpp"
#include "granval/vision/rectifier.hpp"
#include "granval/vision/surface_locator.hpp"
#include "granval/vision/temporal_filter.hpp"
#include "granval/vision/video_source.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

namespace granval::vision {
namespace {

// Rectified columns sampled for the output grid: all of them, or the nearest to x_min + k * dx.
std::vector<int> output_columns(const Rectifier& grid, double dx) {
    std::vector<int> cols;
    if (!(dx > grid.dx())) {
        for (int j = 0; j < grid.cols(); ++j)
            cols.push_back(j);
        return cols;
    }
    const double x_end = grid.x_of_col(grid.cols() - 1);
    for (double x = grid.x_of_col(0); x <= x_end + 1e-12; x += dx) {
        const int j = static_cast<int>(std::lround(grid.col_of_x(x)));
        if (cols.empty() || j > cols.back()) cols.push_back(j);
    }
    return cols;
}

// Fraction of the pixels of a frame difference (CV_8U) above max(10, 5 * 1.4826 * median).
double changed_fraction(const cv::Mat& diff) {
    std::array<std::size_t, 256> hist{};
    for (int i = 0; i < diff.rows; ++i) {
        const unsigned char* p = diff.ptr<unsigned char>(i);
        for (int j = 0; j < diff.cols; ++j)
            ++hist[p[j]];
    }
    const std::size_t total = diff.total();
    std::size_t acc = 0;
    int median = 0;
    while (median < 255 && (acc += hist[static_cast<std::size_t>(median)]) < total / 2)
        ++median;
    const int threshold = std::min(254, std::max(10, static_cast<int>(std::ceil(5 * 1.4826 * median))));
    std::size_t above = 0;
    for (int v = threshold + 1; v < 256; ++v)
        above += hist[static_cast<std::size_t>(v)];
    return static_cast<double>(above) / static_cast<double>(total);
}

std::string settings_text(const ExtractionSettings& s) {
    std::ostringstream o;
    o << "method=" << s.method << " closing_beads=" << s.closing_beads << " front_max_gap=" << s.front_max_gap
      << " background_frames=" << s.background_frames << " smoothing_px=" << s.smoothing_px
      << " column_width_px=" << s.column_width_px << " min_gap_px=" << s.min_gap_px
      << " min_contrast=" << s.min_contrast << " front_min_height=" << s.front_min_height
      << " release_band=" << s.release_band << " release_sigma=" << s.release_sigma
      << " release_min_change=" << s.release_min_change << " temporal_window=" << s.temporal_window;
    return o.str();
}

} // namespace

ExtractResult extract_profiles(const Calibration& cal, const ExtractOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    const std::string where = "video '" + opt.video.string() + "'";
    VideoSource src(opt.video, cal.fps);
    src.set_strict(opt.strict);
    cal.check_frame_size(src.frame_size(), where, opt.warn);
    const Rectifier grid(cal, src.frame_size());
    const ExtractionSettings& set = cal.settings;
    const std::vector<int> columns = output_columns(grid, cal.output_dx);
    const double nan = std::numeric_limits<double>::quiet_NaN();

    ExtractResult res;
    res.pixel_size = grid.dy();
    ProfileSeries& out = res.series;
    out.source = "experiment";
    out.gate_x = cal.gate_x;
    out.flow_direction = cal.flow_direction;
    for (int j : columns)
        out.x.push_back(grid.x_of_col(j));
    std::vector<std::int64_t> kept_frames;
    std::vector<std::int64_t> positions; // per frame measured: its position on the frame grid

    // Band watched for the release: the gate +- release_band, all rows.
    const double c0 = grid.col_of_x(cal.gate_x - set.release_band),
                 c1 = grid.col_of_x(cal.gate_x + set.release_band);
    const int b0 = std::max(0, static_cast<int>(std::floor(std::min(c0, c1))));
    const int b1 = std::min(grid.cols() - 1, static_cast<int>(std::ceil(std::max(c0, c1))));
    const cv::Rect band(b0, 0, b1 - b0 + 1, grid.rows());

    // 1. Background frames.
    std::vector<cv::Mat> still;
    std::vector<cv::Mat> still_bgr; // kept for the overlay and the learned segmentation
    const bool learned = set.method != "ratio";
    cv::Mat frame, grey;
    std::int64_t last_index = -1;
    PrefetchingReader reader(src);         // decoding overlaps the measurement
    std::vector<std::int64_t> still_index; // their positions on the frame grid
    while (static_cast<int>(still.size()) < set.background_frames && reader.next(frame, last_index)) {
        grid.rectify(frame, grey);
        still.push_back(grey.clone());
        still_index.push_back(last_index);
        if (opt.overlay || learned) still_bgr.push_back(frame.clone());
        reader.recycle(std::move(frame));
    }
    if (static_cast<int>(still.size()) < set.background_frames)
        throw Error(where + ": the clip has only " + std::to_string(still.size()) +
                    " frames; expected more than segmentation.background_frames = " +
                    std::to_string(set.background_frames) + " still frames before the release");
    std::optional<BackgroundModel> background;
    std::optional<LearnedSegmentation> segmentation;
    cv::Mat colour;
    if (learned) {
        grid.rectify_colour(still_bgr.front(), colour);
        segmentation.emplace(cal, grid, colour, where);
    } else {
        background.emplace(still, grid, cal, where);
    }
    const SurfaceLocator locator(set, grid.mask());

    std::unique_ptr<OverlayWriter> overlay;
    if (opt.overlay && (opt.overlay_width < 64 || opt.overlay_every < 1))
        throw Error("overlay '" + opt.overlay->string() + "': width " + std::to_string(opt.overlay_width) +
                    " px and every " + std::to_string(opt.overlay_every) +
                    " frames; expected a width >= 64 px and every >= 1");
    if (opt.overlay)
        overlay = std::make_unique<OverlayWriter>(*opt.overlay, src.fps() / opt.overlay_every,
                                                  src.frame_size(), opt.overlay_width);

    std::vector<double> runout; // per frame: distance of the front from the gate, m (NaN: no pile)
    TemporalFilter filter(set.temporal_window, grid.dy(), [&](ProfileFrame&& f) {
        const double fx =
            front_position(out.x, f.h.data(), set.front_min_height, cal.flow_direction, set.front_max_gap);
        runout.push_back((fx - cal.gate_x) * cal.flow_direction);
        if (f.index % opt.every) return;
        kept_frames.push_back(f.index);
        out.h.insert(out.h.end(), f.h.begin(), f.h.end());
        out.confidence.insert(out.confidence.end(), f.confidence.begin(), f.confidence.end());
        out.front.push_back(
            front_position(out.x, f.h.data(), set.front_min_height, cal.flow_direction, set.front_max_gap));
    });

    double live_threshold = std::numeric_limits<double>::infinity();
    bool live_released = false;
    const double gate_col = grid.col_of_x(cal.gate_x);
    cv::Mat fraction, diff, previous;
    std::vector<SurfaceSample> samples;
    std::vector<double> rows(columns.size());
    auto process = [&](std::int64_t index, const cv::Mat& g, const cv::Mat* bgr) {
        // Change of the band since the previous frame (independent noise in still frames, so the baseline
        // of the still frames is unbiased): the fraction of pixels changing by more than five noise
        // deviations, the noise taken from this frame's median change.
        if (previous.empty()) {
            res.change.push_back(0.0);
        } else {
            cv::absdiff(g(band), previous, diff);
            res.change.push_back(changed_fraction(diff));
        }
        g(band).copyTo(previous);
        positions.push_back(index);
        if (segmentation) {
            grid.rectify_colour(*bgr, colour);
            segmentation->locate(colour, columns, samples);
            res.escaped.push_back(segmentation->escaped());
        } else {
            background->foreground(g, fraction);
            locator.locate(fraction, columns, samples);
        }
        ProfileFrame pf;
        pf.index = index;
        pf.h.resize(columns.size());
        pf.confidence.resize(columns.size());
        for (std::size_t c = 0; c < columns.size(); ++c) {
            const SurfaceSample& s = samples[c];
            pf.h[c] = !s.found ? nan : s.grains ? std::max(0.0, grid.y_of_row(s.row)) : 0.0;
            pf.confidence[c] = s.confidence;
            rows[c] = s.found ? (s.grains ? s.row : grid.rows() - 1.0) : nan;
        }
        const bool marker = overlay && bgr && !live_released && res.change.back() > live_threshold;
        live_released = live_released || marker;
        if (overlay && bgr && (marker || index % opt.overlay_every == 0)) {
            const double fx = front_position(out.x, pf.h.data(), set.front_min_height, cal.flow_direction,
                                             set.front_max_gap);
            std::ostringstream label;
            label << "frame " << index << "  t = " << src.time_of(index) << " s"
                  << (live_released ? "  released" : "");
            overlay->write(*bgr, grid, columns, rows, std::isfinite(fx) ? grid.col_of_x(fx) : nan, gate_col,
                           label.str(), marker);
        }
        filter.push(std::move(pf));
    };
    for (std::size_t k = 0; k < still.size(); ++k)
        process(still_index[k], still[k], still_bgr.empty() ? nullptr : &still_bgr[k]);
    {
        double mean = 0;
        for (double c : res.change)
            mean += c;
        live_threshold = mean / static_cast<double>(res.change.size()) + set.release_min_change;
    }
    still.clear();
    still_bgr.clear();
    while (reader.next(frame, last_index)) {
        grid.rectify(frame, grey);
        process(last_index, grey, &frame);
        reader.recycle(std::move(frame));
    }
    filter.flush();
    if (overlay) overlay->close();
    res.frames_read = src.counts().read;
    res.frames_skipped = src.counts().skipped;
    res.gaps = src.counts().gaps;
    res.frames_missing = src.counts().missing;
    res.last_frame = src.last_index();
    res.truncated = src.truncated();
    for (const std::string& note : src.notes())
        opt.warn(note);
    if (res.truncated)
        opt.warn(where + " is truncated: the container announces " + std::to_string(src.expected_frames()) +
                 " frames but the stream ends after " + std::to_string(res.frames_read + res.frames_skipped) +
                 "; last good frame " + std::to_string(res.last_frame) + ", the profiles up to it are kept");
    // The release functions see one value per frame measured, frame k at k / fps; their times map back to
    // the frame grid, piecewise linearly across gaps.
    const auto video_time = [&](double t_seq) {
        const double s = t_seq * src.fps();
        const auto n = static_cast<double>(positions.size());
        double p = 0;
        if (s <= 0 || positions.size() < 2) {
            p = static_cast<double>(positions.front()) + s;
        } else if (s >= n - 1) {
            p = static_cast<double>(positions.back()) + (s - (n - 1));
        } else {
            const auto k = static_cast<std::size_t>(std::floor(s));
            const auto a = static_cast<double>(positions[k]), b = static_cast<double>(positions[k + 1]);
            p = a + (s - static_cast<double>(k)) * (b - a);
        }
        return p / src.fps();
    };
    const auto grid_frame = [&](std::int64_t k) {
        return k >= 0 && k < static_cast<std::int64_t>(positions.size())
                   ? positions[static_cast<std::size_t>(k)]
                   : k;
    };

    // 2. The release: given, before the clip (the pile had already left the column), or detected.
    double t0 = opt.detect_t0 ? std::numeric_limits<double>::quiet_NaN() : opt.t0.value_or(set.t0);
    std::string t0_method = "given (release.t0 / --t0)";
    if (std::isfinite(t0) && t0 > src.time_of(res.last_frame))
        throw Error(where + ": the release t0 = " + config::format_real(t0) + " s (" +
                    (opt.t0 ? "--t0" : "release.t0") + ") is later than the clip's last frame (frame " +
                    std::to_string(res.last_frame) + " at " +
                    config::format_real(src.time_of(res.last_frame)) +
                    " s); expected a release time within the clip or before it");
    const double moved = std::max(cal.grain_diameter, set.release_band);
    // The ratio segmentation: a pile already past the gate in frame 0. (The learned one watches grains
    // escaping under the plate instead, below: a bright plate can read as grains in the profile.)
    const std::optional<ReleaseExtrapolation> e =
        !std::isfinite(t0) && res.escaped.empty() && !runout.empty() && runout.front() > moved
            ? extrapolate_release(runout, src.fps())
            : std::nullopt;
    if (!std::isfinite(t0) && res.escaped.empty() && !runout.empty() && runout.front() > moved && !e)
        opt.warn(where + ": in frame 0 the front is already " + config::format_real(runout.front()) +
                 " m past the gate but the early runout does not grow; the release is detected from the gate "
                 "band instead; give --t0 SECONDS (negative: before the first frame) if it is known");
    if (e) {
        t0 = video_time(e->t0);
        res.release_before_clip = true;
        res.t0_uncertainty = e->uncertainty;
        std::ostringstream m;
        m << "before the clip: the front is " << runout.front() << " m past the gate in frame 0; t0 = " << t0
          << " s +- " << e->uncertainty << " s extrapolated from the runout of frames 0.." << e->frames - 1;
        t0_method = m.str();
        opt.warn(where + ": the clip starts after the release; " + t0_method +
                 "; give --t0 SECONDS if the release time is known");
    }
    // A detected release, its frames mapped onto the clip's frame grid (gaps included).
    auto adopt = [&](const auto& r, const std::string& how) {
        res.release = r;
        res.release.t0 = video_time(r.t0);
        res.release.first_changed = grid_frame(r.first_changed);
        res.release_detected = true;
        t0 = res.release.t0;
        t0_method = "detected: " + how + std::to_string(res.release.first_changed);
    };
    if (!std::isfinite(t0) && !res.escaped.empty()) {
        // Learned segmentation: the release is when grains leave the column under the lifting plate.
        if (const auto r = release_from_escape(res.escaped, src.fps(), 0.1))
            adopt(*r, "grains leave the column past the gate, first frame ");
    }
    if (!std::isfinite(t0)) {
        const auto r = detect_release(res.change, set.background_frames, src.fps(), set);
        if (!r) {
            std::size_t kmax = 0;
            for (std::size_t k = 0; k < res.change.size(); ++k)
                if (res.change[k] > res.change[kmax]) kmax = k;
            std::ostringstream msg;
            msg << where << ": no release detected in frames 0.." << res.last_frame
                << ": the largest change in the gate band is "
                << (res.change.empty() ? 0.0 : res.change[kmax]) << " of its pixels (frame " << kmax
                << "), below the threshold of the still frames plus "
                << "release.min_change = " << set.release_min_change
                << "; the clip may start after the release or show no collapse; give the release time with "
                   "--t0 SECONDS (negative: before the first frame) or release.t0";
            throw Error(msg.str());
        }
        adopt(*r, "change in the gate band, first changed frame ");
    }
    // A pile that moved while its front never passed the gate flowed against tank.flow_direction.
    if (out.nt() >= 2 && !runout.empty()) {
        double farthest = -std::numeric_limits<double>::infinity(), change = 0;
        for (double r : runout)
            if (std::isfinite(r)) farthest = std::max(farthest, r);
        int n = 0;
        for (std::size_t i = 0; i < out.nx(); ++i) {
            const double a = out.h[i], b = out.h[(out.nt() - 1) * out.nx() + i];
            if (std::isfinite(a) && std::isfinite(b)) change += std::abs(b - a), ++n;
        }
        change = n ? change / n : 0.0;
        if (farthest <= moved && change > 0.5 * moved)
            opt.warn(where + ": the pile moved (mean height change " + config::format_real(change) +
                     " m) but its front never passed the gate at x = " + config::format_real(cal.gate_x) +
                     " m in tank.flow_direction = " + std::to_string(cal.flow_direction) +
                     "; the grains may flow the other way: check tank.flow_direction");
    }
    out.t0 = t0;
    for (std::int64_t k : kept_frames)
        out.t.push_back(src.time_of(k) - t0);

    out.provenance["file"] = opt.video.string();
    out.provenance["content_hash"] = content_hash(opt.video);
    out.provenance["codec"] = src.codec();
    out.provenance["fps"] = config::format_real(src.fps());
    out.provenance["frames"] = std::to_string(res.frames_read);
    out.provenance["frames_skipped"] = std::to_string(res.frames_skipped);
    out.provenance["frame_gaps"] =
        std::to_string(res.gaps) + " (" + std::to_string(res.frames_missing) + " frames missing)";
    out.provenance["frame_times"] = src.codec() == "image folder" ? "frame numbers in the file names"
                                    : src.timestamps_used()       ? "container timestamps"
                                                                  : "frame count";
    out.provenance["frame_size"] =
        std::to_string(src.frame_size().width) + "x" + std::to_string(src.frame_size().height);
    out.provenance["truncated"] =
        res.truncated ? "yes, last good frame " + std::to_string(res.last_frame) : "no";
    out.provenance["calibration_file"] = cal.source;
    if (cal.synthetic)
        out.provenance["synthetic"] = "rendered by granval render: known truth, not laboratory footage";
    out.provenance["calibration"] = cal.toml_text;
    out.provenance["calibration_method"] = cal.method;
    out.provenance["reprojection_rms_px"] = config::format_real(cal.reprojection_rms_px);
    out.provenance["thresholds"] = settings_text(set);
    out.provenance["t0_method"] = t0_method;
    if (res.release_before_clip) out.provenance["t0_uncertainty_s"] = config::format_real(res.t0_uncertainty);
    out.provenance["segmentation"] = set.method;
    if (background) out.provenance["grain_ratio"] = config::format_real(background->grain_ratio());
    if (segmentation) {
        const Separation& sep = segmentation->separation();
        out.provenance["grain_diameter_m"] = config::format_real(cal.grain_diameter);
        out.provenance["classifier_held_out_accuracy"] = config::format_real(sep.held_out_accuracy);
        out.provenance["grain_background_contrast"] = "brightness " + config::format_real(sep.brightness) +
                                                      ", texture " + config::format_real(sep.texture);
    }
    out.provenance["pixel_size_m"] = config::format_real(grid.dy());
    out.provenance["extractor"] = std::string("granval ") + GRANVAL_VERSION + " libvision";
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
}

} // namespace granval::vision
