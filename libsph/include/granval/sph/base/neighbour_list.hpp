#pragma once
// Neighbour (Verlet) list with a skin, for the pair loops of one particle set with itself. For each particle
// i it holds the partners j with |x_i - x_j| <= support + skin at the positions of its last build (the
// reference positions), found through the set's cell list (neighbours.hpp), in struct-of-arrays form: row
// offsets and partner indices. While no particle has moved more than skin / 2 from its reference position,
// every pair within the support is in the list, so the pair loops may reuse it over steps and sub-steps
// instead of walking 2 reach + 1 cell ranges: with cells of one support the walk examines 9 support^2 of
// candidates (about 52 per particle in the two-fluid cases), the list pi (support + skin)^2 (about 23 at
// the default skin), read through gathers. stale() tells when to rebuild.
//
// The set may be reordered between builds (its cell list sorts it by cell every step): permute() carries
// the list over to the new order. Each row is kept in ascending partner order and padded with i itself to
// a whole number of lane blocks (pair_blocks.hpp), so a row is a function of the reference positions and
// the current order alone: a list rebuilt from saved reference positions (a resumed run) equals the one
// carried over, and the sums read in the same order. The padding adds exact zeros in loops whose pair term
// vanishes for j = i (gradients, and every term multiplied by x_i - x_j or v_i - v_j).
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/pair_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granval::sph {

/// Skin of the neighbour lists, as a fraction of the kernel support: the list holds the pairs within
/// (1 + kNeighbourSkin) support. Larger skins rebuild less often but gather more candidates per pair loop
/// (docs/benchmarks.md, "Figures behind constants in the code").
inline constexpr double kNeighbourSkin = 0.1;

template <int Dim, class Real>
class NeighbourList {
public:
    using Index = std::int32_t; ///< 32-bit: one vector gather instruction per lane block on AVX2

    /// Builds the list of `set` (sorted by `cells`, the cell list of its current positions) for the pairs
    /// within support + skin of the reference positions ref (nullptr: the current positions). ref, when
    /// given, is indexed like the set and within skin / 2 of the current positions.
    void build(const CellList<Dim, Real>& cells, const ParticleSet<Dim, Real>& set, Real support, Real skin,
               const std::array<const Real*, Dim>* ref = nullptr) {
        static_assert(Dim == 2, "the neighbour list is implemented for 2D, as the cell list");
        const std::size_t n = set.size();
        support_ = support;
        skin_ = skin;
        for (int d = 0; d < Dim; ++d)
            ref_[d].assign(ref ? (*ref)[d] : set.x[d].data(), (ref ? (*ref)[d] : set.x[d].data()) + n);
        const Real radius = support + skin, radius2 = radius * radius;
        // Current positions are within skin / 2 of the reference ones: the walk covers radius + skin.
        const CellGrid<Dim, Real>& grid = cells.grid();
        const auto reach =
            static_cast<std::int64_t>(std::ceil((radius + skin) * static_cast<Real>(grid.reach()) / support));
        const std::int64_t nx = grid.extent(0), ny = grid.extent(1);
        offsets_.assign(n + 1, 0);
        index_.clear();
        index_.reserve(n * 32);
        for (std::size_t i = 0; i < n; ++i) {
            const Real xi = ref_[0][i], yi = ref_[1][i];
            const std::int64_t cx = grid.coord(0, set.x[0][i]), cy = grid.coord(1, set.x[1][i]);
            const std::int64_t x0 = std::max<std::int64_t>(cx - reach, 0), x1 = std::min(cx + reach, nx - 1);
            for (std::int64_t y = std::max<std::int64_t>(cy - reach, 0); y <= std::min(cy + reach, ny - 1);
                 ++y) {
                const std::size_t b = cells.cell_begin(y * nx + x0), e = cells.cell_begin(y * nx + x1 + 1);
                for (std::size_t j = b; j < e; ++j) {
                    const Real dx = xi - ref_[0][j], dy = yi - ref_[1][j];
                    if (dx * dx + dy * dy <= radius2) index_.push_back(static_cast<Index>(j));
                }
            }
            finish_row(i);
        }
    }

    /// True when the list must be rebuilt before the next pair loop: a particle of `set` moved more than
    /// skin / 2 from its reference position (or non-finitely), or the set's size changed, or never built.
    [[nodiscard]] bool stale(const ParticleSet<Dim, Real>& set) const {
        const std::size_t n = set.size();
        if (offsets_.empty() || offsets_.size() != n + 1) return true;
        const Real half = Real(0.5) * skin_, limit = half * half;
        const Real *const x = set.x[0].data(), *const y = set.x[1].data();
        const Real *const x0 = ref_[0].data(), *const y0 = ref_[1].data();
        bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            const Real dx = x[i] - x0[i], dy = y[i] - y0[i];
            moved = moved || !(dx * dx + dy * dy <= limit); // NaN is stale
        }
        return moved;
    }

    /// Carries the list over to the set reordered so that new particle i is old particle from[i].
    void permute(const std::vector<std::size_t>& from) {
        const std::size_t n = from.size();
        to_.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            to_[from[i]] = static_cast<Index>(i);
        std::vector<Index> offsets(n + 1, 0);
        for (std::size_t i = 0; i < n; ++i)
            offsets[i + 1] = offsets[i] + (offsets_[from[i] + 1] - offsets_[from[i]]);
        spare_.resize(index_.size());
        for (std::size_t i = 0; i < n; ++i) {
            const Index* src = index_.data() + offsets_[from[i]];
            Index* const dst = spare_.data() + offsets[i];
            const Index len = offsets[i + 1] - offsets[i];
            for (Index k = 0; k < len; ++k)
                dst[k] = to_[static_cast<std::size_t>(src[k])];
            sort_row(dst, len);
        }
        offsets_.swap(offsets);
        index_.swap(spare_);
        for (int d = 0; d < Dim; ++d) {
            spare_ref_.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                spare_ref_[i] = ref_[d][from[i]];
            ref_[d].swap(spare_ref_);
        }
    }

    /// Partners of particle i: indices [row_begin(i), row_end(i)) of partners(), a whole number of lane
    /// blocks of kPairLanes<Real>.
    [[nodiscard]] const Index* partners() const {
        return index_.data();
    }
    [[nodiscard]] std::size_t row_begin(std::size_t i) const {
        return static_cast<std::size_t>(offsets_[i]);
    }
    [[nodiscard]] std::size_t row_end(std::size_t i) const {
        return static_cast<std::size_t>(offsets_[i + 1]);
    }
    /// The reference positions (of the last build, in the current order), for checkpoints.
    [[nodiscard]] const std::array<std::vector<Real>, Dim>& reference() const {
        return ref_;
    }
    [[nodiscard]] std::size_t entries() const {
        return index_.size();
    }
    [[nodiscard]] bool empty() const {
        return offsets_.empty();
    }
    /// Forgets the list, so that the next stale() is true.
    void clear() {
        offsets_.clear();
    }

private:
    static constexpr Index kLanes = static_cast<Index>(detail::kPairLanes<Real>);

    void finish_row(std::size_t i) {
        const auto begin = static_cast<Index>(offsets_[i]);
        auto len = static_cast<Index>(index_.size()) - begin;
        while (len % kLanes != 0) {
            index_.push_back(static_cast<Index>(i));
            ++len;
        }
        sort_row(index_.data() + begin, len);
        offsets_[i + 1] = begin + len;
    }

    /// Insertion sort: the rows are short and, carried over a reordering, nearly sorted.
    static void sort_row(Index* row, Index len) {
        for (Index k = 1; k < len; ++k) {
            const Index v = row[k];
            Index m = k;
            for (; m > 0 && row[m - 1] > v; --m)
                row[m] = row[m - 1];
            row[m] = v;
        }
    }

    Real support_ = 0, skin_ = 0;
    std::vector<Index> offsets_, index_, spare_, to_;
    std::array<std::vector<Real>, Dim> ref_;
    std::vector<Real> spare_ref_;
};

} // namespace granval::sph
