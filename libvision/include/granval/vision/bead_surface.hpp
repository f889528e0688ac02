#pragma once
// The granular surface from a grain probability map, with rules sized in bead diameters D (docs/vision.md):
//   1. grains are the pixels of probability >= 0.5; a morphological closing with a disc of closing_beads * D
//      joins beads across the dark gaps and shaded undersides between them;
//   2. the pile is the union of the closed regions that touch the floor band (the lowest D / 2 of rows):
//      detached beads in flight and clumps above a gap are not pile;
//   3. in each column the surface is the top of the pile (its upper envelope; holes below it count as pile),
//      located to sub-pixel where the probability map crosses 0.5 between the top pixel and the one above;
//   4. columns of the gate band are unknown while the plate covers them: while more than a fifth of their
//      rows still look like the first frame's plate (grey level within cover_tolerance of it).
// Confidence of a surface: the step of the mean probability from D / 2 below it to D / 2 above it (1 for a
// certain classifier and a clean edge). Confidence of a zero (no pile at the floor): 1 minus the largest
// grain probability in that column's floor band, so a zero contradicting the grain map is not trusted.
#include "granval/vision/surface_locator.hpp"

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace granval::vision {

struct BeadRules {
    double bead_px = 10.0;       ///< bead diameter on the working grid (px)
    double closing_beads = 0.5;  ///< diameter of the closing disc, in beads
    double cover_tolerance = 12; ///< grey levels: gate band pixels this close to the first frame are covered
};

class BeadSurface {
public:
    /// gate_cols: first and last working-grid column of the gate band (empty when first > last); mask:
    /// working-grid pixels ignored (255), e.g. timestamps; plate: the first frame's grey image there.
    BeadSurface(const BeadRules& rules, std::pair<int, int> gate_cols, const cv::Mat& mask,
                const cv::Mat& plate_grey);

    /// One sample per working-grid column. Not thread-safe (scratch).
    void locate(const cv::Mat& probability, const cv::Mat& grey, std::vector<SurfaceSample>& out) const;

private:
    BeadRules rules_;
    std::pair<int, int> gate_cols_;
    cv::Mat mask_, plate_, kernel_;
    int floor_band_ = 1, reach_ = 1;
    mutable cv::Mat grains_, labels_;
};

} // namespace granval::vision
