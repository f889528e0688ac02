// The side walls' Coulomb friction on a plane-strain skeleton (models/side_wall_friction.hpp): 2 tan(delta_w)
// |sigma'_zz| / W per unit volume against the slip, nothing at rest or without out-of-plane compression, and
// never more than stops the particle within the step.
#include "granval/sph/models/flow_angles.hpp"
#include "granval/sph/models/side_wall_friction.hpp"
#include "model_test_util.hpp"

#include <cmath>
#include <numbers>

using namespace granval::sph;
using granval::sph::test::eps;

template <class Real>
class SideWalls : public ::testing::Test {};
TYPED_TEST_SUITE(SideWalls, granval::sph::test::Precisions);

TYPED_TEST(SideWalls, CoulombDragOfTwoWallsAgainstTheSlip) {
    using Real = TypeParam;
    const double mu = std::tan(20.0 * std::numbers::pi / 180.0), width = 0.1;
    const auto walls = SideWallFriction<Real>::from(radians(20.0), width);
    ASSERT_TRUE(walls.active());
    EXPECT_NEAR(walls.coefficient, Real(2 * mu / width), 10 * eps<Real>() * Real(2 * mu / width));
    // 300 Pa of out-of-plane compression on grains of apparent density 1375 kg/m^3, sliding at (0.03, -0.04)
    const Real szz = -300, rho = 1375, vx = Real(0.03), vy = Real(-0.04), dt = Real(1e-5);
    const Real f = walls.damping(vx, vy, szz, rho, dt);
    const double a = 2 * mu / width * 300.0 / 1375.0; // m/s^2, along -v
    EXPECT_NEAR(f * std::hypot(vx, vy), a, 1e-5 * a) << "the magnitude is Coulomb's, whatever the direction";
    EXPECT_NEAR(walls.damping(-vx, Real(0.5) * vy, szz, rho, dt) * std::hypot(-vx, Real(0.5) * vy), a,
                1e-5 * a);
}

TYPED_TEST(SideWalls, NothingAtRestInTensionOrWhenOff) {
    using Real = TypeParam;
    const auto walls = SideWallFriction<Real>::from(radians(20.0), 0.1);
    EXPECT_EQ(walls.damping(Real(0), Real(0), Real(-300), Real(1375), Real(1e-5)), Real(0));
    EXPECT_EQ(walls.damping(Real(0.1), Real(0), Real(0), Real(1375), Real(1e-5)), Real(0))
        << "a particle at the tension cut-off presses nothing on the walls";
    EXPECT_EQ(walls.damping(Real(0.1), Real(0), Real(50), Real(1375), Real(1e-5)), Real(0));
    EXPECT_FALSE(SideWallFriction<Real>::from(radians(0.0), 0.1).active());
    EXPECT_FALSE(SideWallFriction<Real>::from(radians(20.0), 0.0).active());
    EXPECT_EQ(SideWallFriction<Real>::from(radians(0.0), 0.1).damping(Real(0.1), Real(0), Real(-300), Real(1375),
                                                             Real(1e-5)),
              Real(0));
}

TYPED_TEST(SideWalls, NeverReversesTheSlipWithinAStep) {
    using Real = TypeParam;
    const auto walls = SideWallFriction<Real>::from(radians(20.0), 0.1);
    // a = 0.16 m/s^2 would take 1.6e-5 m/s off in 1e-4 s; a particle at 1e-6 m/s is stopped, not reversed
    const Real v = Real(1e-6), dt = Real(1e-4);
    const Real f = walls.damping(v, Real(0), Real(-300), Real(1375), dt);
    EXPECT_NEAR(f * dt, Real(1), 10 * eps<Real>());
}
