#pragma once
// Calibration of side-view footage (CAL.toml, docs/calibration.md): the map from image pixels to tank
// coordinates (x along the floor, y up from the floor, metres), by one of
//   - "scale": a scale from ruler points with a known spacing plus the floor line (a similarity map), or
//   - "homography": image points and their tank coordinates, >= 4 pairs (cv::findHomography),
// optionally after a lens model from chessboard images (cv::calibrateCamera). Each records its reprojection
// RMS in pixels. CAL also holds the region analysed, the gate, the flow direction, masks for overlays such as
// timestamps, and the extraction thresholds, so one file says everything a result depends on.
#include "granval/core/schema.hpp"

#include <filesystem>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace granval::vision {

/// The CAL.toml schema: every key, its type, unit, default, range and meaning (docs/calibration.md).
const config::Schema& calibration_schema();

struct LensModel {
    bool enabled = false;
    cv::Matx33d camera = cv::Matx33d::eye(); ///< fx 0 cx; 0 fy cy; 0 0 1 (px)
    std::vector<double> distortion;          ///< k1 k2 p1 p2 [k3 ...], OpenCV's order
    double rms_px = 0.0;                     ///< reprojection RMS of cv::calibrateCamera
};

/// Thresholds and switches of the extraction (section [segmentation], [front], [release], [temporal]).
struct ExtractionSettings {
    int background_frames = 8;         ///< still frames before the release forming the background model
    std::string method = "ratio";      ///< segmentation: "ratio", "gmm" or "forest" ("auto" resolved)
    double closing_beads = 0.5;        ///< learned segmentation: closing disc diameter, beads
    double front_max_gap = 0.0;        ///< m, profile gaps shorter than this do not end the pile
    double smoothing_px = 1.0;         ///< sigma of the vertical Gaussian applied to each column's profile
    int column_width_px = 1;           ///< image columns averaged per output sample
    int min_gap_px = 4;                ///< a surface must be followed by this many background rows (bubbles)
    double min_contrast = 0.08;        ///< minimum |1 - grain/background| ratio for grains to count as found
    double front_min_height = 0.002;   ///< m, the pile height the front is defined by
    double release_band = 0.012;       ///< m, half-width of the band around the gate watched for the release
    double release_sigma = 8.0;        ///< release: change above baseline by this many baseline deviations
    double release_min_change = 0.002; ///< least fraction of the band changing counted as the release
    double t0 = std::numeric_limits<double>::quiet_NaN(); ///< s, release in video time; NaN: detect
    int temporal_window = 3;                              ///< 1 (none), 3 or 5: centred median over frames
};

class Calibration {
public:
    std::string method = "scale";                   ///< "scale" or "homography"
    cv::Matx33d image_to_tank = cv::Matx33d::eye(); ///< undistorted image px -> tank m (homogeneous)
    double reprojection_rms_px = 0.0;
    LensModel lens;

    double x_min = 0.0, x_max = 0.3; ///< m, region analysed along the floor
    double y_max = 0.1;              ///< m, region analysed above the floor
    double output_dx = 0.0;          ///< m, spacing of the output x grid; 0: one sample per pixel column
    double gate_x = 0.0;             ///< m, the column face (gate) at release
    double gate_width = 0.003;       ///< m, thickness of the gate plate seen edge-on, on the downstream side
    int flow_direction = +1;
    double grain_diameter = 0.0; ///< m, bead diameter (tank.grain_diameter); 0: not given
    double column_height = 0.0;  ///< m, height of the standing column in the first frame; 0: unknown
    double fps = 0.0;            ///< frames per second; 0: from the video file
    cv::Size frame_size;    ///< px, the frames the calibration was made on (video.frame_width/height); 0: not
                            ///< recorded
    bool synthetic = false; ///< rendered by granval render, not filmed (video.synthetic)
    std::vector<cv::Rect> masks; ///< image px: ignored regions (timestamps, labels)
    /// Undistorted image px the map was made from: the ruler then the two floor points (scale), or the
    /// homography's image points (for `granval calibrate --check`).
    std::vector<cv::Point2d> measured_points;
    ExtractionSettings settings;

    std::string source;    ///< where it came from (for messages)
    std::string toml_text; ///< resolved CAL as TOML (provenance)

    /// Undistorted-image point (px) to tank (m) and back.
    [[nodiscard]] cv::Point2d to_tank(cv::Point2d image_px) const;
    [[nodiscard]] cv::Point2d to_image(cv::Point2d tank_m) const;
    /// Lens: distorted (recorded) image px <-> undistorted image px. Identity without a lens model.
    [[nodiscard]] cv::Point2d undistort(cv::Point2d recorded_px) const;
    [[nodiscard]] cv::Point2d distort(cv::Point2d undistorted_px) const;
    /// Recorded image px of tank point (m), through the lens model.
    [[nodiscard]] cv::Point2d tank_to_recorded(cv::Point2d tank_m) const { return distort(to_image(tank_m)); }
    /// Pixel size (m/px) at a tank point: sqrt of the Jacobian determinant of the image->tank map.
    [[nodiscard]] double pixel_size_at(cv::Point2d tank_m) const;

    /// Throws granval::Error naming `source` when the region analysed maps outside a frame of this size,
    /// or the map is degenerate (folds, zero or wildly varying pixel size).
    void check_against_frame(cv::Size frame) const;
    /// Throws granval::Error naming `where`, both sizes and the file when the clip's frames are not the size
    /// the calibration was made for; warns when the file does not record one (older CAL files).
    void check_frame_size(cv::Size frame, const std::string& where,
                          const std::function<void(const std::string&)>& warn) const;
};

/// Throws granval::Error naming `where` when the image->tank map folds or reverses orientation over the
/// region analysed: the image->tank Jacobian determinant (image u right, v up) must be positive throughout
/// and the map's horizon (where the homogeneous weight vanishes) must lie outside the region.
void check_map_orientation(const cv::Matx33d& image_to_tank, double x_min, double x_max, double y_max,
                           const std::string& where);

/// Reads and checks CAL.toml (unknown keys, types, ranges, degenerate point sets: errors naming the file).
Calibration load_calibration(const std::filesystem::path& path,
                             const std::vector<std::string>& overrides = {});
/// Parses CAL text (source_name for messages).
Calibration parse_calibration(const std::string& toml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides = {});

/// Similarity map from ruler points (consecutive points `spacing` m apart along the ruler) and two floor
/// points (the first at tank x = origin_x). Returns image->tank; rms receives the ruler reprojection RMS
/// (px).
cv::Matx33d scale_calibration(const std::vector<cv::Point2d>& ruler, double spacing,
                              const std::vector<cv::Point2d>& floor, double origin_x, double* rms_px,
                              const std::string& where);
/// Homography from >= 4 image/tank pairs; rms receives the image-space reprojection RMS (px).
cv::Matx33d homography_calibration(const std::vector<cv::Point2d>& image,
                                   const std::vector<cv::Point2d>& tank, double* rms_px,
                                   const std::string& where);
/// Lens model from chessboard images (inner corners pattern, square size m); throws when fewer than 3
/// images show the pattern.
LensModel lens_from_chessboards(const std::vector<std::filesystem::path>& images, cv::Size pattern,
                                double square);

} // namespace granval::vision
