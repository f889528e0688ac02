#pragma once
// The learned segmentation of one clip (docs/vision.md, "Learned segmentation"): frames are resampled onto a
// working grid on which a bead spans about ten pixels (INTER_AREA, an integer-free factor of at least 1),
// described by bead-scale features, classified by a GrainClassifier trained on the first frame, and the
// surface is located by BeadSurface. Training regions from CAL: grains upstream of the gate, more than half a
// bead from the gate and from the end of the region analysed, below tank.column_height less one bead (the
// lower half of the region when unknown); background downstream of the gate band by more than half a bead,
// and upstream above the column top plus one bead. Masked pixels train neither. Grains escaping under the
// lifting plate mark the release (escaped()).
#include "granval/vision/bead_surface.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/grain_classifier.hpp"
#include "granval/vision/rectifier.hpp"

#include <memory>
#include <string>
#include <vector>

namespace granval::vision {

class LearnedSegmentation {
public:
    /// first_bgr: the first frame, rectified (Rectifier::rectify_colour). Throws granval::Error naming
    /// `where` when the regions are too small or the classifier cannot tell grains from background.
    LearnedSegmentation(const Calibration& cal, const Rectifier& grid, const cv::Mat& first_bgr,
                        const std::string& where);

    /// Surface samples for the listed rectified-grid columns; rows in rectified-grid rows.
    void locate(const cv::Mat& bgr, const std::vector<int>& columns, std::vector<SurfaceSample>& out) const;

    /// Of the last frame located: the fraction of the escape box (from the column face to a bead past the
    /// gate plate, one bead high on the floor) holding grains where the first frame showed something else
    /// (grey level changed by 12 or more): 0 before the release, rising as grains come out under the plate.
    [[nodiscard]] double escaped() const { return escaped_; }
    [[nodiscard]] const Separation& separation() const { return classifier_->separation(); }
    [[nodiscard]] double bead_px() const { return bead_px_; }
    /// The last frame's grain probability on the working grid (for overlays and tests).
    [[nodiscard]] const cv::Mat& probability() const { return p_; }

private:
    void prepare(const cv::Mat& bgr) const; // working-grid colour, grey and features

    double sx_ = 1, sy_ = 1; // rectified px per working px
    double bead_px_ = 10;    // bead diameter on the working grid
    cv::Size work_;
    std::unique_ptr<GrainClassifier> classifier_;
    std::unique_ptr<BeadSurface> surface_;
    mutable cv::Mat small_, grey_, features_, p_;
    mutable std::vector<SurfaceSample> work_samples_;
    cv::Rect escape_box_;
    mutable double escaped_ = 0.0;
    cv::Mat first_grey_;
    mutable cv::Mat changed_;
};

} // namespace granval::vision
