#include "granval/sph/base/neighbour_list.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/solvers/soil_state.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <random>
#include <set>

using namespace granval::sph;

namespace {
ParticleSet<2, double> random_set(std::size_t n, unsigned seed, double size) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, size);
    ParticleSet<2, double> s;
    s.name = "test";
    for (std::size_t i = 0; i < n; ++i)
        s.add(Vec<2, double>{{u(rng), u(rng)}}, 1000.0, 1.0, static_cast<std::int64_t>(i));
    return s;
}
} // namespace

TEST(CellList, FindsExactlyThePairsOfABruteForceSearch) {
    const double support = 0.07;
    ParticleSet<2, double> a = random_set(1500, 1, 1.0);
    ParticleSet<2, double> b = random_set(700, 2, 1.0);
    const CellGrid<2, double> grid(Vec<2, double>{{0.0, 0.0}}, Vec<2, double>{{1.0, 1.0}}, support);
    CellList<2, double> cells_b;
    cells_b.build(grid, b);
    for (std::size_t i = 0; i < a.size(); ++i) {
        std::set<std::int64_t> found, expected;
        const Vec<2, double> p = a.position(i);
        cells_b.for_each_range(p, [&](std::size_t s, std::size_t e) {
            for (std::size_t j = s; j < e; ++j)
                if (norm2(p - b.position(j)) < support * support) found.insert(b.id[j]);
        });
        for (std::size_t j = 0; j < b.size(); ++j)
            if (norm2(p - b.position(j)) < support * support) expected.insert(b.id[j]);
        ASSERT_EQ(found, expected) << "particle " << i;
    }
}

TEST(CellList, ReorderingKeepsEveryFieldWithItsParticle) {
    ParticleSet<2, double> s = random_set(500, 3, 1.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
        s.v[0][i] = static_cast<double>(s.id[i]) * 2.0;
        s.rho[i] = static_cast<double>(s.id[i]) + 0.5;
    }
    const auto x_of = [&](std::int64_t id) {
        ParticleSet<2, double> ref = random_set(500, 3, 1.0);
        return ref.x[0][static_cast<std::size_t>(id)];
    };
    const CellGrid<2, double> grid(Vec<2, double>{{0.0, 0.0}}, Vec<2, double>{{1.0, 1.0}}, 0.05);
    CellList<2, double> cells;
    cells.build(grid, s);
    for (std::size_t i = 0; i < s.size(); ++i) {
        EXPECT_DOUBLE_EQ(s.v[0][i], static_cast<double>(s.id[i]) * 2.0);
        EXPECT_DOUBLE_EQ(s.rho[i], static_cast<double>(s.id[i]) + 0.5);
        EXPECT_DOUBLE_EQ(s.x[0][i], x_of(s.id[i]));
    }
    // sorted by cell: cell index is non-decreasing along the arrays
    for (std::size_t i = 1; i < s.size(); ++i)
        EXPECT_LE(grid.index(s.position(i - 1)), grid.index(s.position(i)));
}

TEST(CellList, ParticleOutsideTheDomainIsANamedError) {
    ParticleSet<2, double> s = random_set(10, 4, 1.0);
    s.x[1][3] = 5.0;
    const CellGrid<2, double> grid(Vec<2, double>{{0.0, 0.0}}, Vec<2, double>{{1.0, 1.0}}, 0.1);
    CellList<2, double> cells;
    try {
        cells.build(grid, s);
        FAIL();
    } catch (const granval::Error& e) {
        EXPECT_NE(std::string(e.what()).find("particle 3"), std::string::npos) << e.what();
    }
    s.x[1][3] = std::nan("");
    EXPECT_THROW(cells.build(grid, s), granval::Error);
}

TEST(CellList, PairOnceVisitsEveryPairWithinTheSupportExactlyOnce) {
    const double support = 0.07;
    for (const int reach : {1, 2}) {
        ParticleSet<2, double> a = random_set(1500, 3, 1.0);
        const CellGrid<2, double> grid(Vec<2, double>{{0.0, 0.0}}, Vec<2, double>{{1.0, 1.0}}, support,
                                       reach);
        CellList<2, double> cells;
        cells.build(grid, a);
        std::set<std::pair<std::int64_t, std::int64_t>> found, expected;
        std::size_t visits = 0;
        cells.for_each_pair_once([&](std::size_t i, auto&& partners) {
            partners([&](std::size_t b, std::size_t e) {
                for (std::size_t j = b; j < e; ++j) {
                    ASSERT_NE(i, j);
                    if (norm2(a.position(i) - a.position(j)) >= support * support) continue;
                    ++visits;
                    found.insert(std::minmax(a.id[i], a.id[j]));
                }
            });
        });
        for (std::size_t i = 0; i < a.size(); ++i)
            for (std::size_t j = i + 1; j < a.size(); ++j)
                if (norm2(a.position(i) - a.position(j)) < support * support)
                    expected.insert(std::minmax(a.id[i], a.id[j]));
        EXPECT_EQ(found, expected) << "reach " << reach;
        EXPECT_EQ(visits, expected.size()) << "reach " << reach << ": a pair was visited twice";
        EXPECT_GT(expected.size(), 5000U);
    }
}

namespace {
/// Ids of the partners of particle i in a neighbour list (the padding, i itself, once).
std::set<std::int64_t> list_partners(const NeighbourList<2, double>& list, const ParticleSet<2, double>& s,
                                     std::size_t i) {
    std::set<std::int64_t> ids;
    for (std::size_t k = list.row_begin(i); k < list.row_end(i); ++k)
        ids.insert(s.id[static_cast<std::size_t>(list.partners()[k])]);
    return ids;
}
} // namespace

TEST(NeighbourList, HoldsEveryPairWithinTheSupportUntilAParticleMovesHalfTheSkin) {
    const double support = 0.07, skin = 0.01;
    ParticleSet<2, double> s = random_set(1500, 5, 1.0);
    for (std::size_t i = 0; i < s.size(); ++i) { // away from the domain's edges, so moves stay inside
        s.x[0][i] = 0.05 + 0.9 * s.x[0][i];
        s.x[1][i] = 0.05 + 0.9 * s.x[1][i];
    }
    const CellGrid<2, double> grid(Vec<2, double>{{0.0, 0.0}}, Vec<2, double>{{1.0, 1.0}}, support);
    CellList<2, double> cells;
    cells.build(grid, s);
    NeighbourList<2, double> list;
    EXPECT_TRUE(list.stale(s));
    list.build(cells, s, support, skin);
    EXPECT_FALSE(list.stale(s));
    // Every particle moves by just under skin / 2 in a random direction, and the set is re-sorted.
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double a = angle(rng);
        s.x[0][i] += 0.499 * skin * std::cos(a);
        s.x[1][i] += 0.499 * skin * std::sin(a);
    }
    const std::vector<std::int64_t> before = s.id;
    cells.build(grid, s);
    ASSERT_NE(before, s.id) << "the moves should reorder the set";
    list.permute(old_index_by_id(before, s.id));
    EXPECT_FALSE(list.stale(s));
    for (std::size_t i = 0; i < s.size(); ++i) {
        const std::set<std::int64_t> found = list_partners(list, s, i);
        ASSERT_EQ((list.row_end(i) - list.row_begin(i)) % detail::kPairLanes<double>, 0u);
        ASSERT_TRUE(std::is_sorted(list.partners() + list.row_begin(i), list.partners() + list.row_end(i)));
        for (std::size_t j = 0; j < s.size(); ++j) {
            if (norm2(s.position(i) - s.position(j)) < support * support) {
                ASSERT_TRUE(found.count(s.id[j])) << "pair " << s.id[i] << ", " << s.id[j] << " missing";
            }
        }
    }
    // A list rebuilt from the reference positions (a resumed run) equals the one carried over.
    NeighbourList<2, double> rebuilt;
    const std::array<const double*, 2> ref{list.reference()[0].data(), list.reference()[1].data()};
    rebuilt.build(cells, s, support, skin, &ref);
    ASSERT_EQ(rebuilt.entries(), list.entries());
    for (std::size_t i = 0; i < s.size(); ++i)
        ASSERT_EQ(rebuilt.row_end(i), list.row_end(i));
    EXPECT_TRUE(std::equal(list.partners(), list.partners() + list.entries(), rebuilt.partners()));
    // One particle further than skin / 2 makes the list stale.
    s.x[0][7] = list.reference()[0][7] + 0.502 * skin;
    s.x[1][7] = list.reference()[1][7];
    EXPECT_TRUE(list.stale(s));
}
