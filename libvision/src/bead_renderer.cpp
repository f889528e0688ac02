#include "granval/vision/bead_renderer.hpp"

#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granval::vision {
namespace {

constexpr double kPitch = 1.04; // bead spacing along a layer, in diameters
constexpr double kLayer = 0.9;  // layer spacing, in diameters

double unit_hash(std::int64_t a, std::int64_t b, std::uint32_t seed) {
    auto h = static_cast<std::uint32_t>(a * 2654435761LL) ^ static_cast<std::uint32_t>(b * 40503LL) ^
             (seed * 2246822519u);
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 12;
    h *= 0x297a2d39u;
    h ^= h >> 15;
    return (h & 0xffffffu) / 16777216.0;
}

} // namespace

ParticleFrames read_particle_frames(const std::filesystem::path& path, const std::string& set) {
    const std::string where = "particles '" + path.string() + "'";
    if (!std::filesystem::exists(path)) throw Error(where + ": no such file");
    h5::Handle file = h5::open_file(path);
    if (!h5::exists(file, "snapshots"))
        throw Error(where + ": no /snapshots group; expected a run's particles.h5");
    h5::Handle snaps = h5::open_group(file, "snapshots");
    std::vector<std::string> names = h5::children(snaps);
    std::sort(names.begin(), names.end());
    ParticleFrames out;
    for (const std::string& name : names) {
        h5::Handle g = h5::open_group(snaps, name);
        const auto time = h5::read_attribute_double(g, "time");
        if (!time) throw Error(where + ": snapshot " + name + " has no attribute 'time'");
        if (!h5::exists(g, set))
            throw Error(where + ": snapshot " + name + " has no particle set '" + set +
                        "'; expected the grains' set (soil in granval's granular runs)");
        h5::Handle s = h5::open_group(g, set);
        std::vector<hsize_t> dims;
        const std::vector<double> p = h5::read_dataset<double>(s, "position", &dims);
        if (dims.size() != 2 || dims[1] < 2 || dims[0] == 0)
            throw Error(where + ": snapshot " + name + "/" + set +
                        "/position is not an [N, 3] array of N > 0");
        if (!out.t.empty() && !(*time > out.t.back()))
            throw Error(where + ": snapshot " + name + " at t = " + std::to_string(*time) +
                        " s does not follow t = " + std::to_string(out.t.back()) + " s");
        out.t.push_back(*time);
        auto& x = out.x.emplace_back();
        auto& y = out.y.emplace_back();
        for (hsize_t i = 0; i < dims[0]; ++i) {
            x.push_back(p[i * dims[1]]);
            y.push_back(p[i * dims[1] + 1]);
        }
    }
    if (out.t.empty()) throw Error(where + ": /snapshots holds no snapshot");
    return out;
}

void beads_under_profile(const std::function<double(double)>& h, double x_min, double x_max, double slide,
                         double face, double column_height, const BeadPacking& p, std::vector<Bead>& out) {
    out.clear();
    const double d = p.diameter, r = 0.5 * d, pitch = kPitch * d;
    const int dir = p.flow_direction;
    double top = 0;
    for (double x = x_min; x <= x_max; x += 0.25 * d)
        top = std::max(top, h(x));
    const int layers = static_cast<int>(std::ceil(top / (kLayer * d))) + 1;
    const double scale = std::max(column_height, top);
    std::vector<double> below, here; // x of the beads drawn in the layer below and in this one
    for (int l = 0; l < layers; ++l) {
        const double cy0 = r + l * kLayer * d;
        const double offset = dir * slide * std::clamp(cy0 / std::max(scale, d), 0.0, 1.0);
        // Layers start at the end wall (odd ones half a spacing out), so the first bead touches it.
        const double phase = (l % 2 ? 0.5 : 0.0) * pitch;
        const double far = dir > 0 ? x_max - p.wall_x : p.wall_x - x_min;
        const auto count = static_cast<std::int64_t>(std::ceil(far / pitch)) + 1;
        // A slid layer starts further out: its beads fill it back to the end wall, so the wall is not
        // left bare behind the slide.
        const auto first = -static_cast<std::int64_t>(std::ceil(std::abs(offset) / pitch));
        here.clear();
        for (std::int64_t i = first; i <= count; ++i) {
            const std::uint32_t id = static_cast<std::uint32_t>(i * 131 + l) ^ (p.seed * 7919u);
            Bead b;
            b.r = r * (0.97 + 0.03 * unit_hash(i, l, p.seed + 2));
            b.x = p.wall_x + dir * (r + phase + static_cast<double>(i) * pitch) + offset +
                  0.05 * d * (unit_hash(i, l, p.seed) - 0.5);
            b.y = l == 0 ? b.r : cy0 + 0.04 * d * (unit_hash(i, l, p.seed + 1) - 0.5);
            b.shade = 0.8 + 0.4 * unit_hash(i, l, p.seed + 3);
            b.spin = 6.2832 * unit_hash(i, l, p.seed + 4);
            b.id = id;
            if (b.x < x_min - d || b.x > x_max + d) continue;
            if ((b.x - p.wall_x) * dir < b.r - 0.05 * d) continue;        // inside the end wall
            if ((b.x - p.wall_x) * dir < b.r) b.x = p.wall_x + dir * b.r; // against the end wall
            if (std::isfinite(face) && (b.x + dir * b.r - face) * dir > 0) continue;
            if (b.y > h(b.x) - d / 6) continue;
            if (l > 0) { // supported by a bead of the layer below
                const auto it = std::lower_bound(below.begin(), below.end(), b.x - 0.8 * pitch);
                if (it == below.end() || *it > b.x + 0.8 * pitch) continue;
            }
            here.push_back(b.x);
            out.push_back(b);
        }
        std::sort(here.begin(), here.end());
        std::swap(below, here);
        if (below.empty()) break;
    }
}

void beads_from_particles(const ParticleFrames& pf, double t, const BeadPacking& p, std::vector<Bead>& out) {
    out.clear();
    const std::size_t n = pf.t.size();
    std::size_t k = static_cast<std::size_t>(std::upper_bound(pf.t.begin(), pf.t.end(), t) - pf.t.begin());
    std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k, n - 1);
    double w = (a != b) ? (t - pf.t[a]) / (pf.t[b] - pf.t[a]) : 0.0;
    if (pf.x[a].size() != pf.x[b].size()) { // counts differ: the nearest output
        if (w > 0.5) a = b;
        w = 0.0;
    }
    double y_low = std::numeric_limits<double>::infinity();
    for (double y : pf.y.front())
        y_low = std::min(y_low, y);
    const double r = 0.5 * p.diameter, lift = r - y_low;
    for (std::size_t i = 0; i < pf.x[a].size(); ++i) {
        Bead bd;
        bd.x = pf.x[a][i] * (1 - w) + pf.x[b][i] * w;
        bd.y = pf.y[a][i] * (1 - w) + pf.y[b][i] * w + lift;
        bd.r = r * (0.97 + 0.03 * unit_hash(static_cast<std::int64_t>(i), 7, p.seed + 2));
        bd.shade = 0.8 + 0.4 * unit_hash(static_cast<std::int64_t>(i), 7, p.seed + 3);
        bd.spin = 6.2832 * unit_hash(static_cast<std::int64_t>(i), 7, p.seed + 4);
        bd.id = static_cast<std::uint32_t>(i) ^ (p.seed * 7919u);
        bd.y = std::max(bd.y, bd.r);
        if ((bd.x - p.wall_x) * p.flow_direction < bd.r) bd.x = p.wall_x + p.flow_direction * bd.r;
        out.push_back(bd);
    }
}

void rolling_beads(double front, double travelled, int count, const BeadPacking& p, std::vector<Bead>& out) {
    const double d = p.diameter;
    if (!std::isfinite(front) || travelled < 2 * d) return;
    for (int k = 0; k < count; ++k) {
        Bead b;
        const double ahead = (2.2 + 1.8 * k + 0.3 * unit_hash(k, 99, p.seed)) * d;
        b.r = 0.5 * d * (0.97 + 0.03 * unit_hash(k, 98, p.seed));
        b.x = front + p.flow_direction * ahead;
        b.y = b.r;
        b.shade = 0.8 + 0.4 * unit_hash(k, 97, p.seed);
        b.spin = (travelled + ahead) / b.r * p.flow_direction;
        b.id = (0x9e3779b9u + static_cast<std::uint32_t>(k)) ^ p.seed;
        out.push_back(b);
    }
}

void bead_envelope(const std::vector<Bead>& beads, double x0, double dx, std::size_t n,
                   std::vector<double>& h) {
    h.assign(n, 0.0);
    for (const Bead& b : beads) {
        const auto i0 = static_cast<std::ptrdiff_t>(std::ceil((b.x - b.r - x0) / dx));
        const auto i1 = static_cast<std::ptrdiff_t>(std::floor((b.x + b.r - x0) / dx));
        for (std::ptrdiff_t i = std::max<std::ptrdiff_t>(0, i0);
             i <= std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(n) - 1, i1); ++i) {
            const double u = x0 + static_cast<double>(i) * dx - b.x;
            const double top = b.y + std::sqrt(std::max(0.0, b.r * b.r - u * u));
            auto& v = h[static_cast<std::size_t>(i)];
            v = std::max(v, top);
        }
    }
}

BeadIndex::BeadIndex(const std::vector<Bead>& beads, double cell) : beads_(&beads), cell_(cell) {
    if (beads.empty()) return;
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    for (const Bead& b : beads) {
        x0_ = std::min(x0_, b.x), y0_ = std::min(y0_, b.y);
        x1 = std::max(x1, b.x), y1 = std::max(y1, b.y);
    }
    nx_ = static_cast<int>((x1 - x0_) / cell_) + 1;
    ny_ = static_cast<int>((y1 - y0_) / cell_) + 1;
    bins_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
    for (std::size_t i = 0; i < beads.size(); ++i) {
        const int cx = static_cast<int>((beads[i].x - x0_) / cell_),
                  cy = static_cast<int>((beads[i].y - y0_) / cell_);
        bins_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(cx)]
            .push_back(static_cast<std::uint32_t>(i));
    }
}

const Bead* BeadIndex::covering(double x, double y, double& depth) const {
    depth = -std::numeric_limits<double>::infinity();
    if (bins_.empty()) return nullptr;
    const int cx = static_cast<int>(std::floor((x - x0_) / cell_)),
              cy = static_cast<int>(std::floor((y - y0_) / cell_));
    const Bead* best = nullptr;
    for (int j = std::max(0, cy - 1); j <= std::min(ny_ - 1, cy + 1); ++j)
        for (int i = std::max(0, cx - 1); i <= std::min(nx_ - 1, cx + 1); ++i)
            for (std::uint32_t k : bins_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                                         static_cast<std::size_t>(i)]) {
                const Bead& b = (*beads_)[k];
                const double dd = b.r - std::hypot(x - b.x, y - b.y);
                if (dd > depth) depth = dd, best = &b;
            }
    return best;
}

} // namespace granval::vision
