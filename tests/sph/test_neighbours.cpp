#include "granval/sph/base/neighbours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

using namespace granval::sph;

namespace {
ParticleSet<2, double> random_set(std::size_t n, unsigned seed, double size) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, size);
    ParticleSet<2, double> s;
    s.name = "test";
    for (std::size_t i = 0; i < n; ++i) s.add(Vec<2, double>{{u(rng), u(rng)}}, 1000.0, 1.0, static_cast<std::int64_t>(i));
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
    for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LE(grid.index(s.position(i - 1)), grid.index(s.position(i)));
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
