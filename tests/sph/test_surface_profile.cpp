#include "granval/sph/operators/surface_profile.hpp"

#include <gtest/gtest.h>

using namespace granval::sph;

namespace {
ParticleSet<2, double> block(double x0, double x1, double h, double dx, std::int64_t id0 = 0) {
    ParticleSet<2, double> s;
    for (double y = 0.5 * dx; y < h; y += dx)
        for (double x = x0 + 0.5 * dx; x < x1; x += dx) s.add(Vec<2, double>{{x, y}}, 1000.0, 1.0, id0++);
    return s;
}
} // namespace

TEST(SurfaceProfile, ColumnGivesItsHeightAndFrontAtItsFace) {
    const double dx = 0.002;
    const auto s = block(0.0, 0.06, 0.08, dx);
    const auto grid = profile_grid(0.2, dx);
    const SurfaceProfile p = surface_profile(s, dx, grid.size(), dx, 0.06, +1, 2 * dx);
    EXPECT_NEAR(p.h[5], 0.08, 1e-12);
    EXPECT_NEAR(p.h[29], 0.08, 1e-12);
    EXPECT_EQ(p.h[31], 0.0);
    EXPECT_NEAR(p.front, 0.06, 1e-12);
}

TEST(SurfaceProfile, FrontStopsAtAGapLongerThanTheLimitAndFollowsFlowDirection) {
    const double dx = 0.002;
    auto s = block(0.0, 0.06, 0.04, dx);
    auto far = block(0.10, 0.12, 0.004, dx, 100000); // detached blob beyond a 4 cm gap
    for (std::size_t i = 0; i < far.size(); ++i) s.add(far.position(i), 1000.0, 1.0, far.id[i]);
    const auto grid = profile_grid(0.2, dx);
    EXPECT_NEAR(surface_profile(s, dx, grid.size(), dx, 0.06, +1, 2 * dx).front, 0.06, 1e-12);
    EXPECT_NEAR(surface_profile(s, dx, grid.size(), dx, 0.06, +1, 0.05).front, 0.12, 1e-12);
    // flowing towards -x from a gate at 0.12: the front is the left edge of what is connected
    const auto left = block(0.08, 0.12, 0.02, dx);
    EXPECT_NEAR(surface_profile(left, dx, grid.size(), dx, 0.12, -1, 2 * dx).front, 0.08, 1e-12);
}

TEST(SurfaceProfile, AParticleCreepingAcrossABinEdgeMovesTheProfileContinuously) {
    // A pile two particles high with one extra particle on top: as it creeps by 0.3 mm across the edge
    // between two 2 mm bins, each bin's h changes by its area share (0.3 / 2 of a particle), not by a whole
    // particle height; the mean over the profile stays the silhouette's area.
    const double dx = 0.002;
    auto s = block(0.0, 0.06, 0.004, dx);
    const auto grid = profile_grid(0.1, dx);
    auto with_top = [&](double x) {
        auto t = s;
        t.add(Vec<2, double>{{x, 0.005}}, 1000.0, 1.0, 999999);
        return surface_profile(t, dx, grid.size(), dx, 0.06, +1, 2 * dx);
    };
    const SurfaceProfile a = with_top(0.0199), b = with_top(0.0202); // bins 9 and 10 share the edge x = 0.02
    EXPECT_NEAR(a.h[9], 0.004 + 0.002 * (0.020 - (0.0199 - 0.001)) / dx,
                1e-12); // 1.1 mm of its 2 mm in bin 9
    EXPECT_NEAR(b.h[10] - a.h[10], 0.002 * 0.0003 / dx, 1e-12);
    EXPECT_NEAR(a.h[9] - b.h[9], 0.002 * 0.0003 / dx, 1e-12);
    double area_a = 0.0, area_b = 0.0;
    for (std::size_t k = 0; k < grid.size(); ++k)
        area_a += a.h[k] * dx, area_b += b.h[k] * dx;
    EXPECT_NEAR(area_a, 0.06 * 0.004 + dx * dx, 1e-12);
    EXPECT_NEAR(area_b, area_a, 1e-12);
    // a lone particle past the face, half in a bin: the bin holds its centre, so the front reaches its edge
    auto t = s;
    t.add(Vec<2, double>{{0.0625, 0.001}}, 1000.0, 1.0, 999998);
    const SurfaceProfile c = surface_profile(t, dx, grid.size(), dx, 0.06, +1, 2 * dx);
    EXPECT_NEAR(c.front, 0.0635, 1e-12);
    EXPECT_NEAR(c.h[31], 0.002 * 0.75, 1e-12);
}
