#include "granval/vision/grain_classifier.hpp"

#include "granval/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace granval::vision {
namespace {

constexpr int kFeatures = 6;
constexpr std::size_t kMaxSamples = 6000; // per class, before the hold-out split

int odd_box(double bead_px) {
    const int b = std::max(3, static_cast<int>(std::lround(0.25 * bead_px)));
    return b | 1;
}

// Pixel indices where mask != 0, at most kMaxSamples of them, in a fixed pseudo-random order.
std::vector<int> sample_indices(const cv::Mat& mask) {
    std::vector<int> idx;
    for (int i = 0; i < mask.rows; ++i) {
        const unsigned char* m = mask.ptr<unsigned char>(i);
        for (int j = 0; j < mask.cols; ++j)
            if (m[j]) idx.push_back(i * mask.cols + j);
    }
    cv::RNG rng(0x5eed);
    for (std::size_t k = idx.size(); k > 1; --k)
        std::swap(idx[k - 1], idx[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(k)))]);
    if (idx.size() > kMaxSamples) idx.resize(kMaxSamples);
    return idx;
}

cv::Mat gather(const cv::Mat& rows, const std::vector<int>& idx, std::size_t first, std::size_t step) {
    cv::Mat out;
    for (std::size_t k = first; k < idx.size(); k += step)
        out.push_back(rows.row(idx[k]));
    return out;
}

} // namespace

void grain_features(const cv::Mat& bgr, double bead_px, cv::Mat& features) {
    cv::Mat colour, grey;
    bgr.convertTo(colour, CV_32FC3);
    cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(colour, colour, {0, 0}, std::max(0.5, 0.1 * bead_px));
    const int box = odd_box(bead_px);
    cv::Mat mean, sq, sd, gx, gy, energy;
    cv::boxFilter(grey, mean, CV_32F, {box, box}, {-1, -1}, true, cv::BORDER_REFLECT);
    cv::boxFilter(grey.mul(grey), sq, CV_32F, {box, box}, {-1, -1}, true, cv::BORDER_REFLECT);
    cv::max(sq - mean.mul(mean), 0.0, sd);
    cv::sqrt(sd, sd);
    cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 0.125);
    cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 0.125);
    cv::magnitude(gx, gy, energy);
    cv::boxFilter(energy, energy, CV_32F, {box, box}, {-1, -1}, true, cv::BORDER_REFLECT);
    std::vector<cv::Mat> planes;
    cv::split(colour, planes);
    planes.push_back(mean);
    planes.push_back(sd);
    planes.push_back(energy);
    cv::merge(planes, features);
}

GrainClassifier::GrainClassifier(ClassifierKind kind, const cv::Mat& features, const cv::Mat& grain_region,
                                 const cv::Mat& background_region, const std::string& where)
    : kind_(kind) {
    const cv::Mat rows = features.reshape(1, static_cast<int>(features.total()));
    const std::vector<int> gi = sample_indices(grain_region), bi = sample_indices(background_region);
    if (gi.size() < 50 || bi.size() < 50)
        throw Error(
            where + ": the first frame holds " + std::to_string(gi.size()) +
            " pixels of the column region (between the end wall and the gate, below the column top) "
            "and " +
            std::to_string(bi.size()) +
            " of the empty region (downstream of the gate); expected at least 50 of each to learn "
            "the grains' and the background's appearance (check roi, tank.gate_x, tank.column_height)");
    // Even samples train, odd ones are held out.
    const cv::Mat g_train = gather(rows, gi, 0, 2), g_test = gather(rows, gi, 1, 2);
    const cv::Mat b_train = gather(rows, bi, 0, 2), b_test = gather(rows, bi, 1, 2);
    cv::Mat all;
    cv::vconcat(g_train, b_train, all);
    for (int f = 0; f < kFeatures; ++f) {
        cv::Scalar m, s;
        cv::meanStdDev(all.col(f), m, s);
        shift_[f] = m[0];
        scale_[f] = 1.0 / std::max(1e-3, s[0]);
    }
    const auto standardise = [&](const cv::Mat& in) {
        cv::Mat out(in.size(), CV_32F);
        for (int r = 0; r < in.rows; ++r)
            for (int f = 0; f < kFeatures; ++f)
                out.at<float>(r, f) = static_cast<float>((in.at<float>(r, f) - shift_[f]) * scale_[f]);
        return out;
    };
    const cv::Mat gs = standardise(g_train), bs = standardise(b_train);
    if (kind_ == ClassifierKind::gmm) {
        const auto fit = [&](const cv::Mat& s, Mixture& m) {
            cv::Mat jittered(s.size(), CV_64F);
            s.convertTo(jittered, CV_64F);
            cv::Mat noise(s.size(), CV_64F);
            cv::RNG rng(7);
            rng.fill(noise, cv::RNG::NORMAL, 0.0, 1e-3);
            jittered += noise;
            auto em = cv::ml::EM::create();
            em->setClustersNumber(3);
            em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_DIAGONAL);
            em->setTermCriteria({cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5});
            if (!em->trainEM(jittered))
                throw Error(where +
                            ": the Gaussian mixture of the grain/background samples did not converge");
            em->getMeans().convertTo(m.means, CV_64F);
            std::vector<cv::Mat> covs;
            em->getCovs(covs);
            const cv::Mat w = em->getWeights();
            const int k = m.means.rows;
            m.inv_var.create(k, kFeatures, CV_64F);
            m.log_norm.create(k, 1, CV_64F);
            for (int c = 0; c < k; ++c) {
                double log_det = 0;
                for (int f = 0; f < kFeatures; ++f) {
                    const double v = std::max(1e-4, covs[static_cast<std::size_t>(c)].at<double>(f, f));
                    m.inv_var.at<double>(c, f) = 1.0 / v;
                    log_det += std::log(v);
                }
                m.log_norm.at<double>(c) = std::log(std::max(1e-12, w.at<double>(c))) - 0.5 * log_det;
            }
        };
        fit(gs, grains_);
        fit(bs, background_);
        const auto fast = [](const Mixture& m, FastMixture& f) {
            f.k = std::min(8, m.means.rows);
            for (int c = 0; c < f.k; ++c) {
                for (int j = 0; j < kFeatures; ++j) {
                    f.means[c][j] = static_cast<float>(m.means.at<double>(c, j));
                    f.half_inv_var[c][j] = static_cast<float>(0.5 * m.inv_var.at<double>(c, j));
                }
                f.log_norm[c] = static_cast<float>(m.log_norm.at<double>(c));
            }
        };
        fast(grains_, fast_grains_);
        fast(background_, fast_background_);
    } else {
        cv::Mat samples, labels;
        cv::vconcat(gs, bs, samples);
        labels.create(samples.rows, 1, CV_32S);
        labels.rowRange(0, gs.rows).setTo(1);
        labels.rowRange(gs.rows, samples.rows).setTo(0);
        forest_ = cv::ml::RTrees::create();
        forest_->setMaxDepth(10);
        forest_->setMinSampleCount(4);
        forest_->setActiveVarCount(0);
        forest_->setTermCriteria({cv::TermCriteria::COUNT, 24, 0});
        forest_->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, labels));
    }
    // Held-out accuracy and the contrasts named in error messages.
    cv::Mat pg, pb;
    probability_of(standardise(g_test), pg);
    probability_of(standardise(b_test), pb);
    const double right = static_cast<double>(cv::countNonZero(pg >= 0.5f)) / std::max(1, pg.rows) +
                         static_cast<double>(cv::countNonZero(pb < 0.5f)) / std::max(1, pb.rows);
    separation_.held_out_accuracy = 0.5 * right;
    cv::Mat gm, bm; // per-feature means (1 x 6)
    cv::reduce(g_train, gm, 0, cv::REDUCE_AVG, CV_64F);
    cv::reduce(b_train, bm, 0, cv::REDUCE_AVG, CV_64F);
    const auto at = [](const cv::Mat& m, int f) { return m.at<double>(0, f); };
    const double g_grey = (at(gm, 0) + at(gm, 1) + at(gm, 2)) / 3,
                 b_grey = (at(bm, 0) + at(bm, 1) + at(bm, 2)) / 3;
    separation_.brightness = std::abs(g_grey / std::max(1.0, b_grey) - 1.0);
    separation_.texture = std::abs(at(gm, 4) / std::max(1e-3, at(bm, 4)) - 1.0);
    separation_.grain_samples = gi.size();
    separation_.background_samples = bi.size();
}

void GrainClassifier::gmm_posterior(const float* x, int n, bool raw, float* p) const {
    constexpr int kBlock = 128;
    float xs[kFeatures][kBlock], acc[8][kBlock], best[kBlock], ll[2][kBlock];
    float shift[kFeatures], scale[kFeatures];
    for (int f = 0; f < kFeatures; ++f) {
        shift[f] = raw ? static_cast<float>(shift_[f]) : 0.0f;
        scale[f] = raw ? static_cast<float>(scale_[f]) : 1.0f;
    }
    for (int s0 = 0; s0 < n; s0 += kBlock) {
        const int m = std::min(kBlock, n - s0);
        const float* in = x + static_cast<std::ptrdiff_t>(s0) * kFeatures;
        for (int i = 0; i < m; ++i)
            for (int f = 0; f < kFeatures; ++f)
                xs[f][i] = (in[i * kFeatures + f] - shift[f]) * scale[f];
        for (int which = 0; which < 2; ++which) {
            const FastMixture& g = which == 0 ? fast_grains_ : fast_background_;
            for (int c = 0; c < g.k; ++c) {
                float* a = acc[c];
                for (int i = 0; i < m; ++i)
                    a[i] = g.log_norm[c];
                for (int f = 0; f < kFeatures; ++f) {
                    const float mu = g.means[c][f], h = g.half_inv_var[c][f];
                    const float* xf = xs[f];
                    for (int i = 0; i < m; ++i) {
                        const float d = xf[i] - mu;
                        a[i] -= d * d * h;
                    }
                }
            }
            // log sum_c exp(acc_c), about the largest term.
            for (int i = 0; i < m; ++i)
                best[i] = acc[0][i];
            for (int c = 1; c < g.k; ++c)
                for (int i = 0; i < m; ++i)
                    best[i] = std::max(best[i], acc[c][i]);
            for (int c = 0; c < g.k; ++c) {
                for (int i = 0; i < m; ++i)
                    acc[c][i] -= best[i];
                cv::hal::exp32f(acc[c], acc[c], m);
            }
            float* l = ll[which];
            for (int i = 0; i < m; ++i)
                l[i] = acc[0][i];
            for (int c = 1; c < g.k; ++c)
                for (int i = 0; i < m; ++i)
                    l[i] += acc[c][i];
            cv::hal::log32f(l, l, m);
            for (int i = 0; i < m; ++i)
                l[i] += best[i];
        }
        // p = 1 / (1 + exp(log p_b - log p_g)), the difference clamped to +-30.
        for (int i = 0; i < m; ++i)
            ll[0][i] = std::clamp(ll[1][i] - ll[0][i], -30.0f, 30.0f);
        cv::hal::exp32f(ll[0], ll[0], m);
        for (int i = 0; i < m; ++i)
            p[s0 + i] = 1.0f / (1.0f + ll[0][i]);
    }
}

void GrainClassifier::probability_of(const cv::Mat& samples, cv::Mat& p) const {
    p.create(samples.rows, 1, CV_32F);
    if (kind_ == ClassifierKind::gmm) {
        const cv::Mat s = samples.isContinuous() ? samples : samples.clone();
        gmm_posterior(s.ptr<float>(), s.rows, false, p.ptr<float>());
        return;
    }
    cv::Mat votes;
    forest_->getVotes(samples, votes, 0);
    // Row 0 holds the class labels; each further row the votes of one sample.
    const int grain_col = votes.at<int>(0, 0) == 1 ? 0 : 1;
    for (int i = 0; i < samples.rows; ++i) {
        const double g = votes.at<int>(i + 1, grain_col);
        const double total = g + votes.at<int>(i + 1, 1 - grain_col);
        p.at<float>(i) = static_cast<float>(total > 0 ? g / total : 0.5);
    }
}

void GrainClassifier::probability(const cv::Mat& features, cv::Mat& p) const {
    if (kind_ == ClassifierKind::gmm) {
        // Row by row, standardised on the fly; rows in parallel.
        p.create(features.size(), CV_32F);
        cv::parallel_for_(cv::Range(0, features.rows), [&](const cv::Range& r) {
            for (int i = r.start; i < r.end; ++i)
                gmm_posterior(features.ptr<float>(i), features.cols, true, p.ptr<float>(i));
        });
        return;
    }
    const int n = static_cast<int>(features.total());
    cv::Mat rows = features.reshape(1, n).clone();
    for (int i = 0; i < n; ++i) {
        float* r = rows.ptr<float>(i);
        for (int f = 0; f < kFeatures; ++f)
            r[f] = static_cast<float>((r[f] - shift_[f]) * scale_[f]);
    }
    cv::Mat flat;
    probability_of(rows, flat);
    p = flat.reshape(1, features.rows);
}

} // namespace granval::vision
