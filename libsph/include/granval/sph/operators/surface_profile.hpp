#pragma once
// The surface a camera sees, from particles (docs/formats.md, "simulation profiles"):
//   each particle is its own square, x_p +- dx/2 wide and topped at y_p + dx/2; the upper envelope E(x) of
//   the squares is the pile's silhouette, and h(x_k) is the mean of E over bin k (|x - x_k| < dx_bin/2), 0
//   where no square reaches. A column initially H high gives exactly H; a particle creeping across a bin edge
//   moves h continuously (a maximum per bin of the particles whose centres lie in it jumped by a whole
//   particle, which the collapse-duration measure read as motion). front: starting at the gate and walking in
//   the flow direction through bins holding a particle centre, across gaps no longer than `max_gap`, the
//   farthest particle edge x_p + dx/2 (x_p - dx/2 for flow towards -x).
#include "granval/sph/base/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace granval::sph {

struct SurfaceProfile {
    std::vector<double> h; ///< m, per bin
    double front;          ///< m
};

/// Bin centres from 0 to `length` with spacing `bin_dx`.
inline std::vector<double> profile_grid(double length, double bin_dx) {
    const auto n = static_cast<std::size_t>(std::floor(length / bin_dx + 1e-9));
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = (static_cast<double>(k) + 0.5) * bin_dx;
    return x;
}

template <int Dim, class Real>
SurfaceProfile surface_profile(const ParticleSet<Dim, Real>& set, double bin_dx, std::size_t bins, double particle_dx,
                               double gate_x, int flow_direction, double max_gap) {
    SurfaceProfile out{std::vector<double>(bins, 0.0), gate_x};
    std::vector<double> edge(bins, flow_direction > 0 ? -1e300 : 1e300);
    std::vector<char> occupied(bins, 0);
    const double half = 0.5 * particle_dx;
    struct Span {
        double lo, hi, top;
    };
    std::vector<std::vector<Span>> spans(bins); // each particle's square, clipped to the bins it overlaps
    const auto nb = static_cast<std::int64_t>(bins);
    for (std::size_t i = 0; i < set.size(); ++i) {
        const double x = static_cast<double>(set.x[0][i]);
        const double y = static_cast<double>(set.x[1][i]);
        const auto k = static_cast<std::int64_t>(std::floor(x / bin_dx));
        if (k >= 0 && k < nb) {
            const auto kk = static_cast<std::size_t>(k);
            occupied[kk] = 1;
            edge[kk] = flow_direction > 0 ? std::max(edge[kk], x + half) : std::min(edge[kk], x - half);
        }
        const auto k0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((x - half) / bin_dx)));
        const auto k1 =
            std::min<std::int64_t>(nb - 1, static_cast<std::int64_t>(std::floor((x + half) / bin_dx)));
        for (std::int64_t b = k0; b <= k1; ++b) {
            const double lo = std::max(x - half, static_cast<double>(b) * bin_dx);
            const double hi = std::min(x + half, static_cast<double>(b + 1) * bin_dx);
            if (hi > lo) spans[static_cast<std::size_t>(b)].push_back({lo, hi, y + half});
        }
    }
    // Mean of the envelope over each bin: the squares from the highest down, each adding its width not yet
    // covered by a higher one.
    std::vector<std::pair<double, double>> covered;
    for (std::size_t b = 0; b < bins; ++b) {
        auto& sp = spans[b];
        std::sort(sp.begin(), sp.end(), [](const Span& p, const Span& q) { return p.top > q.top; });
        covered.clear();
        double area = 0.0, width = 0.0;
        for (const Span& q : sp) {
            double lo = q.lo, free = 0.0;
            for (const auto& [c0, c1] : covered) { // covered: disjoint, sorted by lo
                if (c1 <= lo) continue;
                if (c0 >= q.hi) break;
                if (c0 > lo) free += c0 - lo;
                lo = std::max(lo, c1);
                if (lo >= q.hi) break;
            }
            if (lo < q.hi) free += q.hi - lo;
            if (free <= 0.0) continue;
            area += free * q.top;
            width += free;
            covered.emplace_back(q.lo, q.hi);
            std::sort(covered.begin(), covered.end());
            std::size_t m = 0; // merge overlapping
            for (std::size_t c = 1; c < covered.size(); ++c) {
                if (covered[c].first <= covered[m].second)
                    covered[m].second = std::max(covered[m].second, covered[c].second);
                else
                    covered[++m] = covered[c];
            }
            covered.resize(m + 1);
            if (width >= bin_dx * (1.0 - 1e-12)) break; // the whole bin is under higher squares
        }
        out.h[b] = area / bin_dx;
    }
    const auto gate_bin = static_cast<std::int64_t>(std::floor(gate_x / bin_dx));
    const auto gap_bins = static_cast<std::int64_t>(std::ceil(max_gap / bin_dx));
    std::int64_t gap = 0;
    for (std::int64_t k = std::clamp<std::int64_t>(gate_bin, 0, static_cast<std::int64_t>(bins) - 1);
         k >= 0 && k < static_cast<std::int64_t>(bins); k += flow_direction) {
        const auto kk = static_cast<std::size_t>(k);
        if (occupied[kk] != 0) {
            gap = 0;
            out.front = flow_direction > 0 ? std::max(out.front, edge[kk]) : std::min(out.front, edge[kk]);
        } else if (++gap > gap_bins) {
            break;
        }
    }
    return out;
}

} // namespace granval::sph
