#pragma once
// Synthetic side-view footage of a collapse with known truth (`granval render`): a profile series (from a
// simulation or the analytic collapse) drawn as a camera would see it: a back wall with a lighting gradient,
// textured grains with anti-aliased edges, the tank's end wall, a ruler under the floor, the gate pulled up
// at the release, optional water (tint, free surface line), a floor reflection of the pile, a dilute cloud
// of grains above the moving surface, a timestamp overlay, blur, sensor noise, compression (MJPEG, H.264), an
// optional perspective tilt and an optional radial lens distortion. Writes the video, the CAL.toml that
// calibrates it and the truth profile series at the frame times (truth.h5, t = 0 at the release, t0 = the
// release in video time). With grains_px > 0 the grains are discrete shaded beads (bead_renderer.hpp) with
// dark gaps, speckle, beads rolling ahead of the front, a bright floor edge, a faint back-glass reflection, a
// beige gate plate that lifts, motion blur from sub-frames averaged over the exposure, bubbles and a
// suspended cloud under water; the truth is then the upper envelope of the beads drawn, averaged over the
// sub-frames of each frame.
#include "granval/core/profile_series.hpp"

#include <filesystem>
#include <limits>
#include <string>

namespace granval::vision {

struct RenderOptions {
    int width = 400, height = 300; ///< px
    double fps = 100.0;
    int still_frames = 12;       ///< frames before the release
    double release_phase = 0.37; ///< the release falls this fraction of a frame after the last still frame
    double duration = -1.0;      ///< s after the release; < 0: to the end of the profile series
    double
        x_left = std::numeric_limits<double>::quiet_NaN(),
        x_right =
            std::numeric_limits<double>::quiet_NaN(); ///< m, visible tank range; NaN: from the profile series
    double floor_strip = 0.1;                         ///< fraction of the frame height below the floor line
    bool water = false;
    double water_depth = 0.14; ///< m, free surface above the floor
    double noise = 2.0;        ///< grey levels, sensor noise (sigma)
    double blur = 0.7;         ///< px, optical blur (Gaussian sigma); 0: none
    double lens_k1 = 0.0;      ///< radial lens distortion (OpenCV k1, focal length = frame width); 0: none
    double tilt = 0.0;         ///< px, keystone: the top corners move inwards by this much
    bool reflection = true;
    bool cloud = false;              ///< dilute grains above the moving surface
    bool timestamp = true;           ///< burnt-in text, masked in CAL.toml
    std::string codec = "mjpg";      ///< "mjpg" (AVI), "h264" (MP4), "png" (image folder)
    int quality = 90;                ///< JPEG quality for mjpg
    double gate_speed = 2.0;         ///< m/s the gate's lower edge rises after the release
    double gate_width = 0.003;       ///< m
    double front_min_height = 0.002; ///< m, front definition written to CAL.toml and used for the truth
    unsigned seed = 1;
    std::string name = "clip"; ///< file stem of the video
    // Bead-level footage (docs/vision.md, "Bead-level footage"): grains_px > 0 draws discrete beads.
    double grains_px = 0.0;            ///< bead diameter, px; 0: grains as a continuous textured layer
    std::filesystem::path particles;   ///< bead mode: place the beads at these particles (particles.h5)
    std::string particle_set = "soil"; ///< the grains' particle set in particles.h5
    int rolling_beads = 3;             ///< bead mode: beads rolling on the floor ahead of the front
    double exposure = 0.5;             ///< bead mode: shutter open for this fraction of a frame (motion blur)
    double start_after = -1.0;         ///< s after the release at which the clip starts; < 0: still frames
};

struct RenderResult {
    std::filesystem::path video, calibration, truth;
    int frames = 0;
    double t0 = 0.0;         ///< s, the release in video time
    double pixel_size = 0.0; ///< m per px at the floor
};

RenderResult render_footage(const ProfileSeries& profiles, const RenderOptions& options,
                            const std::filesystem::path& out_dir);

} // namespace granval::vision
