// Critical-state dilatancy (Pailha & Pouliquen 2009, Eqs. 8-11 of Wang et al. 2017): the sign of psi, the
// relaxation of phi_s towards phi_eq without overshoot for any step, K3 = 0 as the off switch, the shear
// rate measure, and parameter errors naming the key.
#include "granval/sph/models/dilatancy.hpp"
#include "granval/sph/models/drucker_prager.hpp"
#include "model_test_util.hpp"

#include <algorithm>
#include <cmath>

using namespace granval::sph;
using granval::sph::test::eps;

template <class Real>
class Dilatancy : public ::testing::Test {};
TYPED_TEST_SUITE(Dilatancy, granval::sph::test::Precisions);

TYPED_TEST(Dilatancy, DilatancyAngleAndEffectiveFrictionOfTableOne) {
    using Real = TypeParam;
    const auto d = CriticalStateDilatancy<Real>::from(Real(0.58), Real(4));
    EXPECT_NEAR(d.tan_dilatancy(Real(0.55)), Real(-0.12), eps<Real>(64)); // loose: compacts, weaker
    EXPECT_NEAR(d.tan_dilatancy(Real(0.60)), Real(0.08), eps<Real>(64));  // dense: dilates, stronger
    const Real theta = radians(Real(25));
    const FlowAngles<Real> loose = d.angles(Real(0.55), theta), dense = d.angles(Real(0.60), theta);
    EXPECT_NEAR(degrees(loose.dilatancy), Real(-6.8428), Real(1e-3));
    EXPECT_NEAR(degrees(dense.dilatancy), Real(4.5739), Real(1e-3));
    EXPECT_NEAR(loose.friction, theta + loose.dilatancy, eps<Real>(8)); // Eq. (11)
    EXPECT_NEAR(dense.friction, theta + dense.dilatancy, eps<Real>(8));
    EXPECT_EQ(d.dilatancy_angle(Real(0.58)), Real(0));
}

TYPED_TEST(Dilatancy, LooseCompactsAndDenseDilatesTowardsPhiEq) {
    using Real = TypeParam;
    const auto d = CriticalStateDilatancy<Real>::from(Real(0.58), Real(4));
    const Real rate = Real(10), dt = Real(1e-2);
    for (const Real start : {Real(0.55), Real(0.60)}) {
        Real phi = start;
        for (int n = 0; n < 2000; ++n) { // shear strain 200
            const Real next = d.evolve(phi, rate, dt);
            if (start < Real(0.58)) {
                EXPECT_GE(next, phi);
                EXPECT_LE(next, Real(0.58));
            } else {
                EXPECT_LE(next, phi);
                EXPECT_GE(next, Real(0.58));
            }
            phi = next;
        }
        EXPECT_NEAR(phi, Real(0.58), eps<Real>(8));
    }
    // The first step follows Eq. (8): (1/phi) d phi/dt = -tan(psi) gamma_dot.
    const Real phi0 = Real(0.55), small = Real(1e-5);
    EXPECT_NEAR((d.evolve(phi0, rate, small) - phi0) / small, -d.tan_dilatancy(phi0) * rate * phi0,
                Real(1e-3) * Real(0.66) + eps<Real>(4) / small);
}

TYPED_TEST(Dilatancy, ExactUpdateNeverOvershootsAndComposes) {
    using Real = TypeParam;
    const auto d = CriticalStateDilatancy<Real>::from(Real(0.58), Real(4));
    for (const Real start : {Real(0.50), Real(0.55), Real(0.60), Real(0.65)}) {
        for (const Real gamma : {Real(1e3), Real(1e6), Real(1e30), std::numeric_limits<Real>::infinity()}) {
            const Real phi = d.evolve(start, gamma, Real(1));
            EXPECT_NEAR(phi, Real(0.58), eps<Real>(2));
            EXPECT_TRUE(start < Real(0.58) ? phi <= Real(0.58) && phi >= start
                                           : phi >= Real(0.58) && phi <= start);
        }
        // Exact in the strain: one step of 2 dt equals two steps of dt (an Euler step would not).
        const Real one = d.evolve(start, Real(3), Real(0.2));
        const Real two = d.evolve(d.evolve(start, Real(3), Real(0.1)), Real(3), Real(0.1));
        EXPECT_NEAR(one, two, eps<Real>(8));
    }
}

TYPED_TEST(Dilatancy, KThreeZeroSwitchesItOff) {
    using Real = TypeParam;
    const auto d = CriticalStateDilatancy<Real>::from(Real(0.58), Real(0));
    EXPECT_EQ(d.evolve(Real(0.55), Real(1e6), Real(1)), Real(0.55));
    EXPECT_EQ(d.dilatancy_angle(Real(0.55)), Real(0));
    const FlowAngles<Real> a = d.angles(Real(0.55), radians(Real(25)));
    EXPECT_EQ(a.friction, radians(Real(25)));
    EXPECT_EQ(a.dilatancy, Real(0));
}

TYPED_TEST(Dilatancy, ShearRateIsRootJTwoOfThePlaneStrainDeviator) {
    using Real = TypeParam;
    // Plane shear v_x = g y: sqrt(e:e / 2) = g / 2 (half the engineering shear rate), as the authors' code.
    const Real g = Real(6);
    EXPECT_NEAR(equivalent_shear_rate(SymTensor<2, Real>{0, 0, 0, g / 2}), g / 2, eps<Real>(8) * g);
    // In-plane isotropic compression with e_zz = 0 is a 3D distortion: sqrt(1/3) per unit rate.
    EXPECT_NEAR(equivalent_shear_rate(SymTensor<2, Real>{-1, -1, 0, 0}), std::sqrt(Real(1) / Real(3)),
                eps<Real>(8));
    EXPECT_EQ(equivalent_shear_rate(SymTensor<2, Real>{}), Real(0));
}

TYPED_TEST(Dilatancy, PlugsIntoDruckerPragerDenseHardensLooseSoftens) {
    // Constant-volume simple shear (v_x = g y, spin included) of a drained skeleton at p = 10 kPa, angles
    // from the dilatancy model each step, phi_s from Eq. (8): the dense packing dilates plastically, so at
    // fixed volume its pressure and strength rise; the loose one compacts, loses pressure and strength. Both
    // tend to phi_eq. This is the skeleton half of the paper's pore-pressure feedback. (Stiff and undrained,
    // the loose skeleton liquefies to the apex, p = 0; the dense one climbed to about 2.5 MPa with Eq. (3)'s
    // potential as printed, much less with the default eq8 potential, which dilates 18 times less.)
    using Real = TypeParam;
    const auto soil = DruckerPrager<Real>::from(
        {.youngs_modulus = Real(150e6), .poisson_ratio = Real(0.3), .friction_angle = radians(Real(25))});
    const auto dil = CriticalStateDilatancy<Real>::from(Real(0.58), Real(4));
    VelocityGradient<2, Real> L;
    L(0, 1) = Real(1); // 1/s
    const Real dt = Real(1e-5), p0 = Real(1e4);
    for (const Real start : {Real(0.55), Real(0.60)}) {
        SymTensor<2, Real> sigma = SymTensor<2, Real>::isotropic(-p0);
        Real phi = start;
        for (int n = 0; n < 5000; ++n) { // shear strain 0.05
            const StressUpdate<Real> r = soil.update(sigma, L, dt, dil.angles(phi, soil.friction_angle));
            sigma = r.stress;
            phi = dil.evolve(phi, equivalent_shear_rate(strain_rate(L)), dt);
        }
        const Real p = mean_pressure(sigma);
        if (start > Real(0.58)) {
            EXPECT_GT(p, Real(1.05) * p0);
            EXPECT_LT(phi, start);
        } else {
            EXPECT_LT(p, Real(0.95) * p0);
            EXPECT_GT(phi, start);
        }
        // The state sits on the cone of its current effective friction angle.
        const Real friction = dil.angles(phi, soil.friction_angle).friction;
        EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(sigma)), soil.yield_strength(sigma, friction),
                    Real(2e-3) * std::max(p, p0));
    }
}

TEST(DilatancyParameters, BadValuesNameTheirKey) {
    EXPECT_NO_THROW((void)CriticalStateDilatancy<double>::from(0.58, 4.0));
    for (const double phi_eq : {0.0, 1.0, 1.2, -0.1})
        EXPECT_ERROR_NAMES(CriticalStateDilatancy<double>::from(phi_eq, 4.0), "dilatancy.phi_eq");
    EXPECT_ERROR_NAMES(CriticalStateDilatancy<float>::from(0.58f, -1.0f), "dilatancy.k3");
    for (const double phi : {0.0, 1.0, 1.5})
        EXPECT_ERROR_NAMES(validate_initial_solid_fraction(phi), "soil.initial_solid_fraction");
    EXPECT_NO_THROW(validate_initial_solid_fraction(0.55));
}
