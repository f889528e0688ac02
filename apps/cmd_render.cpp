// granval render: synthetic footage with known truth from a profile series or the analytic collapse.
#include "commands.hpp"
#include "granval/core/error.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/vision/analytic_collapse.hpp"
#include "granval/vision/renderer.hpp"

#include <iostream>
#include <memory>

namespace granval::app {

void add_render_command(CLI::App& app) {
    struct Args {
        std::string profiles, analytic, out;
        int flow_direction = 1;
        vision::RenderOptions opt;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd =
        app.add_subcommand("render", "Draw a profile series as realistic side-view footage with known truth");
    cmd->add_option("profiles", args->profiles, "profile series (HDF5) to draw");
    cmd->add_option("--analytic", args->analytic, "draw the analytic collapse instead: dry or water")
        ->check(CLI::IsMember({"dry", "water"}));
    cmd->add_option("--out", args->out, "output folder (video, CAL.toml, truth.h5)")->required();
    cmd->add_option("--flow-direction", args->flow_direction, "analytic collapse: +1 or -1")
        ->check(CLI::IsMember({-1, 1}));
    vision::RenderOptions& o = args->opt;
    cmd->add_option("--width", o.width, "frame width, px")->capture_default_str();
    cmd->add_option("--height", o.height, "frame height, px")->capture_default_str();
    cmd->add_option("--fps", o.fps, "frames per second")->capture_default_str();
    cmd->add_option("--duration", o.duration, "s after the release (default: the whole series)");
    cmd->add_option("--still-frames", o.still_frames, "frames before the release")->capture_default_str();
    cmd->add_option("--release-phase", o.release_phase,
                    "release, as a fraction of a frame after the last still one")
        ->capture_default_str();
    cmd->add_option("--noise", o.noise, "sensor noise sigma, grey levels")->capture_default_str();
    cmd->add_option("--blur", o.blur, "optical blur sigma, px")->capture_default_str();
    cmd->add_option("--tilt", o.tilt, "keystone tilt, px (0: none; > 0 writes a homography calibration)")
        ->capture_default_str();
    cmd->add_option("--lens-k1", o.lens_k1,
                    "radial lens distortion k1 (0: none; writes a [lens] calibration)")
        ->capture_default_str();
    cmd->add_option("--codec", o.codec, "mjpg (AVI), h264 (MP4) or png (image folder)")
        ->check(CLI::IsMember({"mjpg", "h264", "png"}))
        ->capture_default_str();
    cmd->add_option("--quality", o.quality, "JPEG quality for mjpg")->capture_default_str();
    cmd->add_option("--water-depth", o.water_depth, "m, free surface height when under water")
        ->capture_default_str();
    cmd->add_flag("--water,!--dry", o.water,
                  "draw the tank filled with water (default with --analytic water)");
    cmd->add_flag("--cloud", o.cloud, "draw a dilute cloud of grains above the moving surface");
    cmd->add_flag("!--no-reflection", o.reflection, "no floor reflection");
    cmd->add_flag("!--no-timestamp", o.timestamp, "no burnt-in timestamp");
    cmd->add_option("--gate-speed", o.gate_speed, "m/s the gate rises")->capture_default_str();
    cmd->add_option("--seed", o.seed, "random seed (texture, noise)")->capture_default_str();
    cmd->add_option("--name", o.name, "file stem of the video")->capture_default_str();
    cmd->add_option(
           "--grains", o.grains_px,
           "draw discrete beads of this diameter, px (0: a continuous grain layer); the truth is the "
           "upper envelope of the beads drawn")
        ->capture_default_str();
    cmd->add_option("--particles", o.particles,
                    "with --grains: place the beads at a run's particles (particles.h5) instead of packing "
                    "them under the profiles");
    cmd->add_option("--particle-set", o.particle_set, "particle set of the grains in particles.h5")
        ->capture_default_str();
    cmd->add_option("--rolling-beads", o.rolling_beads, "with --grains: beads rolling ahead of the front")
        ->capture_default_str();
    cmd->add_option("--exposure", o.exposure,
                    "with --grains: shutter open for this fraction of a frame (motion blur from sub-frames)")
        ->capture_default_str();
    cmd->add_option("--start-after", o.start_after,
                    "s after the release at which the clip starts (no still frames; default: still frames)");
    cmd->callback([args, cmd] {
        if (!args->opt.particles.empty() && !(args->opt.grains_px > 0))
            throw Error("render: --particles places beads; give --grains D_px as well");
        if (args->profiles.empty() == args->analytic.empty())
            throw Error("render: give either a profile series file or --analytic dry|water");
        ProfileSeries series;
        if (!args->analytic.empty()) {
            series = vision::AnalyticCollapse::preset(args->analytic, args->flow_direction)
                         .series(args->opt.front_min_height);
            if (args->analytic == "water" && cmd->count("--water") + cmd->count("--dry") == 0)
                args->opt.water = true;
        } else {
            series = read_profile_series(args->profiles);
        }
        const vision::RenderResult r = vision::render_footage(series, args->opt, args->out);
        std::cout << "render: " << r.frames << " frames -> " << r.video.string() << "\n  calibration "
                  << r.calibration.string() << "\n  truth " << r.truth.string()
                  << " (release at t0 = " << r.t0 << " s, pixel " << r.pixel_size * 1e3 << " mm)\n";
    });
}

} // namespace granval::app
