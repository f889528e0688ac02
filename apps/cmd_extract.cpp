// granval extract: granular surface profiles, the front and the release from side-view footage.
#include "commands.hpp"
#include "granval/core/error.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/extractor.hpp"

#include <cmath>
#include <iostream>
#include <memory>

namespace granval::app {

void add_extract_command(CLI::App& app) {
    struct Args {
        std::string video, calibration, out, overlay, csv;
        std::vector<std::string> overrides;
        std::string t0 = "";
        int every = 1, overlay_width = vision::ExtractOptions{}.overlay_width, overlay_every = 1;
        bool strict = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("extract", "Extract h(x,t), the front and t0 from side-view footage");
    cmd->add_option("video", args->video, "MP4/H.264, AVI/MJPEG or a folder of numbered images")->required();
    cmd->add_option("--calibration", args->calibration, "CAL.toml (docs/calibration.md)")->required();
    cmd->add_option("--out", args->out, "profile series to write (HDF5)")->required();
    cmd->add_option("--overlay", args->overlay,
                    "QA video with the surface, front and release drawn (.avi or .mp4)");
    cmd->add_option("--overlay-width", args->overlay_width,
                    "px: overlay frames wider than this are drawn scaled down to it")
        ->capture_default_str()
        ->check(CLI::Range(64, 100000));
    cmd->add_option("--overlay-every", args->overlay_every,
                    "draw every n-th frame into the overlay (and the release frame)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    cmd->add_option("--csv", args->csv, "also write the series as CSV");
    cmd->add_option(
        "--t0", args->t0,
        "release time in video time, s (negative: before the first frame; skips the detection), or "
        "'auto' to detect it even when the calibration gives release.t0");
    cmd->add_option("--every", args->every, "keep every n-th frame")->check(CLI::PositiveNumber);
    cmd->add_option("--set", args->overrides, "override a calibration key: section.key=value");
    cmd->add_flag(
        "--strict", args->strict,
        "fail on any skipped (undecodable or wrong-size) frame, gap in the frame times or truncation");
    cmd->callback([args] {
        const vision::Calibration cal = vision::load_calibration(args->calibration, args->overrides);
        vision::ExtractOptions opt;
        opt.video = args->video;
        if (!args->overlay.empty()) opt.overlay = args->overlay;
        opt.every = args->every;
        opt.overlay_width = args->overlay_width;
        opt.overlay_every = args->overlay_every;
        opt.strict = args->strict;
        if (args->t0 == "auto") {
            opt.detect_t0 = true;
        } else if (!args->t0.empty()) {
            std::size_t used = 0;
            double v = 0;
            try {
                v = std::stod(args->t0, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != args->t0.size() || !std::isfinite(v))
                throw Error("--t0 '" + args->t0 + "': expected seconds (e.g. 0.25 or -0.03) or 'auto'");
            opt.t0 = v;
        }
        opt.warn = [](const std::string& m) { std::cerr << "granval: warning: " << m << "\n"; };
        const vision::ExtractResult r = vision::extract_profiles(cal, opt);
        write_profile_series(args->out, r.series);
        if (!args->csv.empty()) write_profile_series_csv(args->csv, r.series);
        std::size_t unknown = 0;
        for (double h : r.series.h)
            unknown += std::isnan(h) ? 1 : 0;
        std::cout << "extract: " << r.frames_read << " frames (" << r.series.nt() << " kept) x "
                  << r.series.nx() << " columns in " << r.seconds << " s ("
                  << static_cast<double>(r.frames_read) / r.seconds << " fps)\n  release t0 = " << r.series.t0
                  << " s (" << r.series.provenance.at("t0_method") << ")\n  frames read " << r.frames_read
                  << ", skipped " << r.frames_skipped << ", gaps " << r.gaps << " (" << r.frames_missing
                  << " frames missing)" << (r.truncated ? ", truncated" : "") << "\n  segmentation "
                  << r.series.provenance.at("segmentation") << "\n  unknown samples " << unknown << " of "
                  << r.series.h.size() << "\n  -> " << args->out << "\n";
    });
}

} // namespace granval::app
