// Every kernel, in float and double: normalised, gradient sums vanish on a lattice, compact support,
// non-negative, and F(r) is (dW/dr)/r.
#include "granval/sph/base/kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granval::sph;

template <class K>
class KernelTest : public ::testing::Test {};

using Kernels = ::testing::Types<WendlandC2<2, double>, WendlandC2<2, float>, CubicSpline<2, double>, CubicSpline<2, float>>;
TYPED_TEST_SUITE(KernelTest, Kernels);

TYPED_TEST(KernelTest, IntegratesToOne) {
    using Real = decltype(TypeParam{}.h);
    const TypeParam k{Real(0.01)};
    const double R = static_cast<double>(k.support());
    const int n = 800;
    const double d = 2.0 * R / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = -R + (i + 0.5) * d, y = -R + (j + 0.5) * d;
            sum += static_cast<double>(k.W(static_cast<Real>(std::hypot(x, y)))) * d * d;
        }
    EXPECT_NEAR(sum, 1.0, 1e-4);
}

TYPED_TEST(KernelTest, GradientSumVanishesOnALattice) {
    using Real = decltype(TypeParam{}.h);
    const double dx = 0.001;
    for (double ratio : {1.2, 1.5, 2.0}) {
        const TypeParam k{static_cast<Real>(ratio * dx)};
        double sx = 0.0, sy = 0.0, scale = 0.0;
        for (int i = -6; i <= 6; ++i)
            for (int j = -6; j <= 6; ++j) {
                if (i == 0 && j == 0) continue;
                const double x = i * dx, y = j * dx;
                const double F = static_cast<double>(k.F(static_cast<Real>(std::hypot(x, y))));
                sx += F * x;
                sy += F * y;
                scale += std::abs(F * x);
            }
        EXPECT_NEAR(sx, 0.0, 1e-6 * scale) << ratio;
        EXPECT_NEAR(sy, 0.0, 1e-6 * scale) << ratio;
    }
}

TYPED_TEST(KernelTest, CompactSupportAndNonNegative) {
    using Real = decltype(TypeParam{}.h);
    const TypeParam k{Real(0.02)};
    EXPECT_EQ(k.W(k.support()), Real(0));
    EXPECT_EQ(k.W(Real(1.5) * k.support()), Real(0));
    EXPECT_EQ(k.F(k.support()), Real(0));
    for (int i = 0; i <= 200; ++i) {
        const Real r = k.support() * static_cast<Real>(i) / Real(200);
        EXPECT_GE(k.W(r), Real(0));
        EXPECT_LE(k.F(r), Real(0)); // monotonically decreasing
    }
}

TYPED_TEST(KernelTest, FIsTheRadialDerivativeOverR) {
    using Real = decltype(TypeParam{}.h);
    const TypeParam k{Real(0.02)};
    for (double q : {0.3, 0.7, 1.0, 1.3, 1.8}) {
        const double r = q * static_cast<double>(k.h);
        const double e = (std::is_same_v<Real, float> ? 1e-2 : 1e-6) * static_cast<double>(k.h);
        const double dWdr = (static_cast<double>(k.W(static_cast<Real>(r + e))) - static_cast<double>(k.W(static_cast<Real>(r - e)))) / (2 * e);
        const double tol = std::is_same_v<Real, float> ? 2e-2 : 1e-6;
        EXPECT_NEAR(static_cast<double>(k.F(static_cast<Real>(r))) * r, dWdr, tol * std::abs(dWdr)) << q;
    }
}

TYPED_TEST(KernelTest, EvaluatorIsWAndFToRounding) {
    using Real = decltype(TypeParam{}.h);
    const TypeParam k{Real(0.02)};
    const auto e = k.evaluator();
    const double eps = std::is_same_v<Real, float> ? 1e-6 : 1e-14;
    for (int i = 0; i <= 230; ++i) {
        const Real r = static_cast<Real>(0.01 * i) * k.h; // past the support: both are exactly 0
        const double f = static_cast<double>(k.F(r)), g = static_cast<double>(e.F(r));
        const double w = static_cast<double>(k.W(r)), v = static_cast<double>(e.W(r));
        EXPECT_NEAR(g, f, 8 * eps * std::abs(static_cast<double>(k.F(Real(0))))) << "r/h = " << 0.01 * i;
        EXPECT_NEAR(v, w, 8 * eps * static_cast<double>(k.W(Real(0)))) << "r/h = " << 0.01 * i;
        if (r >= k.support()) {
            EXPECT_EQ(g, 0.0);
            EXPECT_EQ(v, 0.0);
        }
    }
}

TEST(Kernels, GradientMomentOnALatticeIsNearMinusOneAtTheDefaultSmoothingRatio) {
    // The SPH gradient of f = x, sum_j V_j (x_j - x_i) dW_ij/dx_i, is 1 for a consistent kernel; the default
    // h = 2 dx gets within 0.1 % on a square lattice (h = 1.3 dx: 2.6 % short).
    const double dx = 1.0;
    const WendlandC2<2, double> k{2.0 * dx};
    double m = 0.0;
    for (int i = -5; i <= 5; ++i)
        for (int j = -5; j <= 5; ++j) {
            if (i == 0 && j == 0) continue;
            m += i * dx * (k.F(std::hypot(i * dx, j * dx)) * -i * dx) * dx * dx;
        }
    EXPECT_NEAR(m, 1.0, 1e-3);
}
