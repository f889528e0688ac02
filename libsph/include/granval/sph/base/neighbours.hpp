#pragma once
// Cell-linked neighbour search, built once per step and shared by every pair loop of that step.
// A uniform grid of cells of edge support / reach covers the domain; each particle set is counting-sorted by
// cell (row-major cell index), so the particles of a cell are contiguous and, in 2D, the 2 reach + 1 cells
// of a neighbouring row form ONE contiguous index range. A pair loop visits 2 reach + 1 ranges per particle,
// streaming memory, and vectorises over each range. reach = 1 (cells of one support) is the default: it
// examines 9 support^2 of candidates against 6.25 support^2 for reach = 2, but in 3 ranges instead of 5,
// and the vectorised loops run about twice as fast on the longer ranges (docs/benchmarks.md, "Figures behind
// constants in the code"). Cost O(N) per build.
#include "granval/core/error.hpp"
#include "granval/sph/base/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace granval::sph {

template <int Dim, class Real>
class CellGrid {
public:
    CellGrid() = default;
    /// Covers [lo, hi] with cells of edge >= support / reach; neighbours within `support` are found.
    CellGrid(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, Real support, int reach = 1) : lo_(lo), reach_(reach) {
        const Real cell_size = support / static_cast<Real>(reach);
        static_assert(Dim == 2, "the neighbour grid is implemented for 2D; 3D adds one loop level");
        cells_ = 1;
        for (int d = 0; d < Dim; ++d) {
            n_[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor((hi[d] - lo[d]) / cell_size)) + 1);
            inv_[d] = Real(1) / cell_size;
            cells_ *= n_[d];
        }
        hi_ = hi;
    }
    [[nodiscard]] std::int64_t cells() const { return cells_; }
    [[nodiscard]] int reach() const { return reach_; }
    [[nodiscard]] std::int64_t extent(int d) const { return n_[d]; }
    [[nodiscard]] const Vec<Dim, Real>& lo() const { return lo_; }
    [[nodiscard]] const Vec<Dim, Real>& hi() const { return hi_; }
    [[nodiscard]] bool inside(const Vec<Dim, Real>& p) const {
        for (int d = 0; d < Dim; ++d)
            if (!(p[d] >= lo_[d] && p[d] <= hi_[d])) return false; // NaN is outside
        return true;
    }
    [[nodiscard]] std::int64_t coord(int d, Real xd) const {
        const auto c = static_cast<std::int64_t>((xd - lo_[d]) * inv_[d]);
        return std::clamp<std::int64_t>(c, 0, n_[d] - 1);
    }
    [[nodiscard]] std::int64_t index(const Vec<Dim, Real>& p) const { return coord(1, p[1]) * n_[0] + coord(0, p[0]); }

private:
    Vec<Dim, Real> lo_{}, hi_{};
    std::array<std::int64_t, Dim> n_{};
    std::array<Real, Dim> inv_{};
    std::int64_t cells_ = 0;
    int reach_ = 1;
};

/// Cell offsets of one particle set on a grid: particles of cell c are [start[c], start[c+1]).
template <int Dim, class Real>
class CellList {
public:
    /// Sorts `set` by cell in place (all fields) and records the cell offsets. Throws granval::Error naming
    /// the particle when one is outside the grid (left the domain) or has a non-finite position.
    void build(const CellGrid<Dim, Real>& grid, ParticleSet<Dim, Real>& set) {
        grid_ = &grid;
        const std::size_t n = set.size();
        cell_.resize(n);
        // The cell indices in parallel (the rest of the build is O(n) counting); a particle outside the grid
        // is looked for again on one thread, since an exception cannot leave the parallel loop.
        bool outside = false;
#pragma omp parallel for schedule(static) reduction(|| : outside) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i) {
            const Vec<Dim, Real> p = set.position(i);
            if (grid.inside(p))
                cell_[i] = grid.index(p);
            else
                outside = true;
        }
        for (std::size_t i = 0; i < n && outside; ++i) {
            const Vec<Dim, Real> p = set.position(i);
            if (!grid.inside(p))
                throw Error(set.name + " particle " + std::to_string(set.id[i]) + " at (" +
                            std::to_string(p[0]) + ", " + std::to_string(p[1]) +
                            ") m is outside the domain [" + std::to_string(grid.lo()[0]) + ", " +
                            std::to_string(grid.hi()[0]) + "] x [" + std::to_string(grid.lo()[1]) + ", " +
                            std::to_string(grid.hi()[1]) + "] m (position non-finite or particle escaped)");
        }
        start_.assign(static_cast<std::size_t>(grid.cells()) + 1, 0);
        for (std::size_t i = 0; i < n; ++i) ++start_[static_cast<std::size_t>(cell_[i]) + 1];
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        order_.resize(n);
        fill_.assign(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            order_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(cell_[i])]++)] = i;
        bool sorted = true;
        for (std::size_t i = 0; i < n && sorted; ++i) sorted = order_[i] == i;
        if (!sorted) {
            permute(set);
            fill_.resize(n); // the cells in the new order, for for_each_pair_once
            for (std::size_t i = 0; i < n; ++i)
                fill_[i] = cell_[order_[i]];
            cell_.swap(fill_);
        }
    }

    /// Calls f(begin, end) for each contiguous index range that holds the candidates near position p.
    template <class F>
    void for_each_range(const Vec<Dim, Real>& p, F&& f) const {
        const std::int64_t cx = grid_->coord(0, p[0]), cy = grid_->coord(1, p[1]);
        const std::int64_t nx = grid_->extent(0), ny = grid_->extent(1), r = grid_->reach();
        const std::int64_t x0 = std::max<std::int64_t>(cx - r, 0), x1 = std::min<std::int64_t>(cx + r, nx - 1);
        for (std::int64_t y = std::max<std::int64_t>(cy - r, 0); y <= std::min<std::int64_t>(cy + r, ny - 1); ++y) {
            const auto b = static_cast<std::size_t>(start_[static_cast<std::size_t>(y * nx + x0)]);
            const auto e = static_cast<std::size_t>(start_[static_cast<std::size_t>(y * nx + x1 + 1)]);
            if (b < e) f(b, e);
        }
    }

    /// First particle of cell `cell` (row-major index, in [0, cells()]).
    [[nodiscard]] std::size_t cell_begin(std::int64_t cell) const {
        return static_cast<std::size_t>(start_[static_cast<std::size_t>(cell)]);
    }

    /// The grid of the last build().
    [[nodiscard]] const CellGrid<Dim, Real>& grid() const { return *grid_; }
    /// First particle of cell row y (cells are row-major, y in [0, extent(1)]): the particles of rows
    /// [y0, y1) are [row_begin(y0), row_begin(y1)).
    [[nodiscard]] std::size_t row_begin(std::int64_t y) const {
        return static_cast<std::size_t>(start_[static_cast<std::size_t>(y * grid_->extent(0))]);
    }

    /// Visits every pair of the set within the support once, for pair loops that add each pair's term to
    /// both particles (Newton's third law by construction, half the pair evaluations of a gathering loop).
    /// Calls visit(i, partners) for every particle i; partners(f) calls f(b, e) for each of i's 1 + reach
    /// contiguous ranges of partners j: the rest of its cell row, [i + 1, end of cell cx + reach), and cells
    /// cx - reach .. cx + reach of each of the `reach` rows above, cx being i's cell of the last build().
    ///
    /// Called inside an `omp parallel` region it shares the rows among the threads: a row's pairs touch
    /// only that row and the `reach` rows above, so rows reach + 1 apart share no particle and run
    /// concurrently; the rows of one colour (y mod (reach + 1)) run, then the next colour's, a barrier
    /// between them. visit may therefore add into particle j's entries of a shared array without atomics.
    /// Each entry receives its terms in an order fixed by the particles alone, never by the thread count,
    /// so results do not depend on it. Outside a parallel region it runs on the calling thread. Inside one,
    /// every thread of the team must call it (it holds worksharing loops: not from `single`, `master` or a
    /// branch some threads skip), and visit may write only the entries of i and of the partners it is given.
    template <class Visit>
    void for_each_pair_once(Visit&& visit) const {
        const std::int64_t nx = grid_->extent(0), ny = grid_->extent(1), r = grid_->reach();
        for (std::int64_t colour = 0; colour <= r; ++colour) {
#pragma omp for schedule(dynamic, 1)
            for (std::int64_t y = colour; y < ny; y += r + 1) {
                const std::size_t row_end = row_begin(y + 1);
                const std::int64_t y1 = std::min<std::int64_t>(y + r, ny - 1);
                for (std::size_t i = row_begin(y); i < row_end; ++i) {
                    const std::int64_t cx = cell_[i] - y * nx;
                    const std::int64_t x0 = std::max<std::int64_t>(cx - r, 0);
                    const std::int64_t x1 = std::min<std::int64_t>(cx + r, nx - 1);
                    visit(i, [&](auto&& f) {
                        const std::size_t own_end = cell_begin(y * nx + x1 + 1);
                        if (i + 1 < own_end) f(i + 1, own_end);
                        for (std::int64_t yy = y + 1; yy <= y1; ++yy) {
                            const std::size_t b = cell_begin(yy * nx + x0), e = cell_begin(yy * nx + x1 + 1);
                            if (b < e) f(b, e);
                        }
                    });
                }
            }
        }
    }

private:
    void permute(ParticleSet<Dim, Real>& set) {
        set.for_each_field([&](auto& field) {
            using T = typename std::decay_t<decltype(field)>::value_type;
            std::vector<T>& tmp = scratch<T>();
            const std::size_t n = field.size();
            tmp.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
            for (std::size_t i = 0; i < n; ++i) tmp[i] = field[order_[i]];
            field.swap(tmp); // the old array becomes the scratch of the next field of this type
        });
    }

    template <class T>
    std::vector<T>& scratch() {
        if constexpr (std::is_same_v<T, Real>) return scratch_real_;
        else return scratch_int_;
    }

    const CellGrid<Dim, Real>* grid_ = nullptr;
    std::vector<std::int64_t> cell_; ///< cell of each particle, in the sorted order once build() returns
    std::vector<std::int64_t> start_;
    std::vector<std::int64_t> fill_; ///< build()'s scratch: next free slot per cell, then the sorted cells
    std::vector<std::size_t> order_;
    std::vector<Real> scratch_real_;
    std::vector<std::int64_t> scratch_int_;
};

} // namespace granval::sph
