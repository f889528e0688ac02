#include "granval/vision/front_release.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace granval::vision {

double front_position(const std::vector<double>& x, const double* h, double min_height, int flow_direction,
                      double max_gap) {
    const auto n = static_cast<std::ptrdiff_t>(x.size());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::ptrdiff_t summit = -1;
    for (std::ptrdiff_t i = 0; i < n; ++i)
        if (std::isfinite(h[i]) && h[i] > min_height && (summit < 0 || h[i] > h[summit])) summit = i;
    if (summit < 0) return nan;
    const std::ptrdiff_t step = flow_direction > 0 ? 1 : -1;
    std::ptrdiff_t last = summit;
    for (std::ptrdiff_t i = summit + step; i >= 0 && i < n; i += step) {
        if (!std::isfinite(h[i])) continue;
        if (h[i] > min_height) {
            last = i;
            continue;
        }
        // One low sample with the pile going on behind it is a dropout, not the end of the pile; so is a
        // run of low samples shorter than max_gap.
        const std::ptrdiff_t next = i + step;
        if (next >= 0 && next < n && std::isfinite(h[next]) && h[next] > min_height) continue;
        std::ptrdiff_t resume = -1;
        for (std::ptrdiff_t k = next; max_gap > 0 && k >= 0 && k < n; k += step) {
            if (std::abs(x[static_cast<std::size_t>(k)] - x[static_cast<std::size_t>(last)]) > max_gap) break;
            if (std::isfinite(h[k]) && h[k] > min_height) {
                resume = k;
                break;
            }
        }
        if (resume >= 0) {
            i = resume - step; // the loop steps onto the resumed pile
            continue;
        }
        if (i != last + step) return x[static_cast<std::size_t>(last)]; // unknown samples in between
        const double ha = h[last], hb = h[i];
        const double xa = x[static_cast<std::size_t>(last)], xb = x[static_cast<std::size_t>(i)];
        return xa + (ha - min_height) / (ha - hb) * (xb - xa);
    }
    return x[static_cast<std::size_t>(last)];
}

std::optional<ReleaseExtrapolation> extrapolate_release(const std::vector<double>& runout, double fps) {
    // Least-squares line v = a + b t over the first frames with a known runout.
    std::vector<double> t, r;
    for (std::size_t k = 0; k < runout.size() && t.size() < 4; ++k)
        if (std::isfinite(runout[k])) t.push_back(static_cast<double>(k) / fps), r.push_back(runout[k]);
    if (t.size() < 2) return std::nullopt;
    const auto line_root = [&](const std::vector<double>& v) -> std::optional<double> {
        const auto n = static_cast<double>(t.size());
        double st = 0, sv = 0, stt = 0, stv = 0;
        for (std::size_t i = 0; i < t.size(); ++i)
            st += t[i], sv += v[i], stt += t[i] * t[i], stv += t[i] * v[i];
        const double det = n * stt - st * st;
        const double b = (n * stv - st * sv) / det, a = (sv - b * st) / n;
        if (!(b > 0)) return std::nullopt;
        return -a / b;
    };
    std::vector<double> root(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
        root[i] = std::sqrt(std::max(0.0, r[i]));
    const std::optional<double> linear = line_root(r), accelerated = line_root(root);
    if (!linear || !accelerated) return std::nullopt;
    ReleaseExtrapolation e;
    e.t0 = 0.5 * (*linear + *accelerated);
    e.uncertainty = 0.5 * std::abs(*linear - *accelerated) + 0.5 / fps;
    e.frames = static_cast<int>(t.size());
    return e;
}

std::optional<ReleaseEstimate> release_from_escape(const std::vector<double>& escaped, double fps,
                                                   double threshold) {
    const auto n = escaped.size();
    for (std::size_t k = 1; k < n; ++k) {
        if (!(escaped[k] > threshold && (k + 1 >= n || escaped[k + 1] > threshold))) continue;
        const double next = k + 1 < n ? escaped[k + 1] : escaped[k];
        const double fraction = next > 1e-9 ? std::clamp(escaped[k] / next, 0.0, 1.0) : 0.5;
        ReleaseEstimate r;
        r.first_changed = static_cast<std::int64_t>(k);
        r.t0 = (static_cast<double>(k) - fraction) / fps;
        r.threshold = threshold;
        return r;
    }
    return std::nullopt;
}

std::optional<ReleaseEstimate> detect_release(const std::vector<double>& change, int still_frames, double fps,
                                              const ExtractionSettings& settings) {
    const auto n = static_cast<std::int64_t>(change.size());
    if (n < still_frames + 2) return std::nullopt;
    // Frame 0 has no predecessor: the baseline is frames 1 .. still_frames - 1.
    // Median and median absolute deviation: one odd still frame (a compression glitch) must not lift the
    // threshold above the release.
    std::vector<double> base(change.begin() + 1, change.begin() + still_frames);
    const auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    const double mean = median(base);
    for (double& b : base)
        b = std::abs(b - mean);
    const double sd = 1.4826 * median(base);
    ReleaseEstimate r;
    r.baseline = mean;
    r.threshold = mean + std::max(settings.release_sigma * sd, settings.release_min_change);
    auto at = [&](std::int64_t k) { return change[static_cast<std::size_t>(k)]; };
    for (std::int64_t k = still_frames; k + 1 < n; ++k) {
        if (!(at(k) > r.threshold && at(k + 1) > r.threshold)) continue;
        // Walk back over frames already above the noise (the change may start below the threshold).
        std::int64_t first = k;
        const double noise = mean + std::max(4 * sd, 0.25 * (r.threshold - mean));
        while (first > still_frames && at(first - 1) > noise)
            --first;
        // The change since the previous frame grows with the time elapsed since the release within it:
        // (t_first - t0) / dt = excess(first) / excess(first + 1) while the gate rises steadily.
        const double d0 = at(first) - mean, d1 = at(first + 1) - mean;
        const double dt = 1.0 / fps;
        const double fraction = d1 > 1e-9 ? std::clamp(d0 / d1, 0.0, 1.0) : 0.5;
        r.first_changed = first;
        r.t0 = (static_cast<double>(first) - fraction) * dt;
        return r;
    }
    return std::nullopt;
}

} // namespace granval::vision
