// The rate-dependent critical state (Boyer, Guazzelli & Pouliquen 2011, viscous_rheology.hpp) alone: the
// viscous number's definition in plane shear, mu(I_v) and phi_eq(I_v) at Boyer's own parameters, the static
// limit that leaves the paper's model as it is, the cap where p' -> 0, and parameter errors naming the key.
#include "granval/sph/models/flow_angles.hpp"
#include "granval/sph/models/viscous_rheology.hpp"
#include "model_test_util.hpp"

#include <cmath>

using namespace granval::sph;
using granval::sph::test::eps;

template <class Real>
class ViscousRheologyTest : public ::testing::Test {};
TYPED_TEST_SUITE(ViscousRheologyTest, granval::sph::test::Precisions);

TYPED_TEST(ViscousRheologyTest, ViscousNumberOfAPlaneShearUsesTheEngineeringShearRate) {
    using Real = TypeParam;
    const auto r = ViscousRheology<Real>::from(Real(0.38), Real(0.005), Real(1.2e-2));
    // v_x = g y: D_xy = g / 2, gamma_dot = g; under an isotropic effective pressure p' = 800 Pa.
    const Real g = Real(5), p = Real(800);
    const SymTensor<2, Real> D{Real(0), Real(0), Real(0), g / Real(2)};
    const SymTensor<2, Real> sigma = SymTensor<2, Real>::isotropic(-p);
    EXPECT_NEAR(r.viscous_number(D, sigma), Real(1.2e-2) * g / p, eps<Real>(16) * Real(1.2e-2) * g / p);
    // No shear, or no pore fluid (a dry skeleton): I_v = 0.
    EXPECT_EQ(r.viscous_number(SymTensor<2, Real>{}, sigma), Real(0));
    const auto dry = ViscousRheology<Real>::from(Real(0.38), Real(0.005), Real(0));
    EXPECT_EQ(dry.viscous_number(D, sigma), Real(0));
    // No contact pressure (the free surface, a tension state): capped, not infinite.
    EXPECT_EQ(r.viscous_number(D, SymTensor<2, Real>::isotropic(Real(10))), r.i_v_max);
    EXPECT_EQ(r.viscous_number(Real(1e3), Real(1e-9)), r.i_v_max);
}

TYPED_TEST(ViscousRheologyTest, FrictionAndCriticalFractionAtBoyersParameters) {
    using Real = TypeParam;
    const auto r = ViscousRheology<Real>::from(Real(0.38), Real(0.005), Real(1e-3));
    const Real mu1 = Real(0.32), phi_m = Real(0.585);
    // Eq. (4) at I_v = 0.01: 0.32 + 0.38 / (1 + 0.5) + 0.01 + 2.5 x 0.585 x 0.1 = 0.729583...
    const Real mu = mu1 + r.friction_increase(Real(0.01), phi_m);
    EXPECT_NEAR(mu, Real(0.32 + 0.38 / 1.5 + 0.01 + 0.14625), eps<Real>(64));
    EXPECT_NEAR(std::tan(r.friction_angle(std::atan(mu1), Real(0.01), phi_m)), mu, eps<Real>(256));
    // Eq. (5): phi_m / (1 + 0.1).
    EXPECT_NEAR(ViscousRheology<Real>::critical_fraction(phi_m, Real(0.01)), Real(0.585 / 1.1), eps<Real>(8));
    // mu(I_v) rises and phi_eq(I_v) falls monotonically with I_v.
    Real last_mu = Real(0), last_phi = Real(1);
    for (const Real iv : {Real(1e-6), Real(1e-4), Real(1e-3), Real(1e-2), Real(0.1), Real(0.5)}) {
        const Real m = r.friction_increase(iv, phi_m),
                   f = ViscousRheology<Real>::critical_fraction(phi_m, iv);
        EXPECT_GT(m, last_mu);
        EXPECT_LT(f, last_phi);
        last_mu = m;
        last_phi = f;
    }
}

TYPED_TEST(ViscousRheologyTest, TheStaticLimitIsThePapersFrictionAndCriticalFraction) {
    using Real = TypeParam;
    const auto r = ViscousRheology<Real>::from(Real(0.38), Real(0.005), Real(1.2e-2));
    const Real theta = radians(Real(25));
    EXPECT_EQ(r.friction_increase(Real(0), Real(0.58)), Real(0));
    EXPECT_NEAR(r.friction_angle(theta, Real(0), Real(0.58)), theta, eps<Real>(8));
    EXPECT_EQ(ViscousRheology<Real>::critical_fraction(Real(0.58), Real(0)), Real(0.58));
    // In water at the loose column's I_v ~ 3e-5 the rate part is about 0.01, against tan(theta) = 0.47; in
    // the glycerine solution at I_v ~ 1e-3 it is about a quarter of it.
    EXPECT_LT(r.friction_increase(Real(3e-5), Real(0.58)), Real(0.011));
    EXPECT_GT(r.friction_increase(Real(1e-3), Real(0.58)), Real(0.1));
}

TYPED_TEST(ViscousRheologyTest, BadParametersNameTheirKeys) {
    using Real = TypeParam;
    EXPECT_ERROR_NAMES(ViscousRheology<Real>::from(Real(-0.1), Real(0.005), Real(1e-3)),
                       "soil.rheology_delta_mu");
    EXPECT_ERROR_NAMES(ViscousRheology<Real>::from(Real(0.38), Real(0), Real(1e-3)), "soil.rheology_i0");
    EXPECT_ERROR_NAMES(ViscousRheology<Real>::from(Real(0.38), Real(0.005), Real(-1)),
                       "fluid.dynamic_viscosity");
}
