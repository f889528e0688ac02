#pragma once
// Grain / background segmentation learned from the clip itself (docs/vision.md, "Learned segmentation").
// The first frame shows the column standing between the end wall and the gate (grains) and the tank empty
// downstream of the gate (background); CAL says where both are. Each pixel of a working grid, on which a bead
// spans about ten pixels, is described by six features at the bead scale: its colour (B, G, R after a light
// blur), the local mean and standard deviation of the grey level over a box of half a bead, and the local
// gradient energy (Sobel magnitude averaged over the same box), so that shaded bead undersides, dark gaps
// between beads and speckle are told from a wall of similar mean brightness by texture as well as colour.
// Two classifiers are trained on samples of the two regions:
//   - "gmm": a Gaussian mixture per class (cv::ml::EM, 3 components, diagonal covariances); the grain
//     probability is the posterior with equal priors, p_g / (p_g + p_b);
//   - "forest": random trees (cv::ml::RTrees, 24 trees of depth 10); the probability is the fraction of
//     trees voting "grain".
// Half of the samples are held out: their accuracy, the brightness contrast and the texture contrast of the
// two regions are kept for the error messages and the provenance.
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <string>

namespace granval::vision {

enum class ClassifierKind { gmm, forest };

/// Per-pixel features (CV_32FC(6)) of a BGR image on the working grid; bead_px is the bead diameter there.
void grain_features(const cv::Mat& bgr, double bead_px, cv::Mat& features);

struct Separation {
    double held_out_accuracy = 0.0; ///< fraction of held-out samples classified right (both classes)
    double brightness = 0.0;        ///< |mean grey of grains / mean grey of background - 1|
    double texture = 0.0;           ///< |local deviation of grains / that of background - 1|
    std::size_t grain_samples = 0, background_samples = 0;
};

class GrainClassifier {
public:
    /// Trains on the first frame's features: grain samples where grain_region != 0, background samples
    /// where background_region != 0 (CV_8U masks of the working grid). Throws granval::Error naming
    /// `where` when a region has fewer than 50 pixels.
    GrainClassifier(ClassifierKind kind, const cv::Mat& features, const cv::Mat& grain_region,
                    const cv::Mat& background_region, const std::string& where);

    /// Grain probability (CV_32F, [0, 1]) of every pixel of a feature image.
    void probability(const cv::Mat& features, cv::Mat& p) const;

    [[nodiscard]] const Separation& separation() const { return separation_; }
    [[nodiscard]] ClassifierKind kind() const { return kind_; }

private:
    struct Mixture {
        cv::Mat means, inv_var; // k x 6, CV_64F
        cv::Mat log_norm;       // k x 1: log weight - 0.5 log det - const
    };
    /// The same mixture in float, for the per-pixel evaluation.
    struct FastMixture {
        int k = 0;
        float means[8][6] = {}, half_inv_var[8][6] = {}, log_norm[8] = {};
    };
    /// Grain posterior of n pixels whose six features are interleaved in x; standardised first when
    /// `raw`. Vectorised over the pixels (OpenCV's SIMD exp and log).
    void gmm_posterior(const float* x, int n, bool raw, float* p) const;
    void probability_of(const cv::Mat& samples, cv::Mat& p) const; // N x 6 (standardised) -> N x 1

    ClassifierKind kind_;
    cv::Vec<double, 6> shift_, scale_; // standardisation of the features
    Mixture grains_, background_;
    FastMixture fast_grains_, fast_background_;
    cv::Ptr<cv::ml::RTrees> forest_;
    Separation separation_;
};

} // namespace granval::vision
