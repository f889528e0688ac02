// Drucker-Prager soil of Wang et al. 2017 (Eqs. 1-7) with Bui et al. 2008's regularisation, tested as a pure
// constitutive law: Hooke below yield, return onto the cone, objectivity under spin, dilatancy sign, no
// tension without cohesion, the geostatic state, and parameter errors naming the case-file key.
#include "granval/sph/models/drucker_prager.hpp"
#include "model_test_util.hpp"

#include <cmath>

using namespace granval::sph;
using granval::sph::test::eps;

namespace {

/// Table I of Wang et al. 2017: E = 150 MPa, nu = 0.3, theta = 25 deg, c = 0; psi = 0 unless a test sets it.
template <class Real>
DruckerPrager<Real> table_one(Real dilatancy_deg = 0, Real cohesion = 0) {
    return DruckerPrager<Real>::from({.youngs_modulus = Real(150e6),
                                      .poisson_ratio = Real(0.3),
                                      .friction_angle = radians(Real(25)),
                                      .dilatancy_angle = radians(dilatancy_deg),
                                      .cohesion = cohesion});
}

template <class Real>
VelocityGradient<2, Real> gradient(Real dvx_dx, Real dvx_dy, Real dvy_dx, Real dvy_dy) {
    VelocityGradient<2, Real> L;
    L(0, 0) = dvx_dx, L(0, 1) = dvx_dy, L(1, 0) = dvy_dx, L(1, 1) = dvy_dy;
    return L;
}

/// A state on the cone at mean pressure p: isotropic -p plus the shear that sqrt(J2) allows.
template <class Real>
SymTensor<2, Real> on_cone(const DruckerPrager<Real>& m, Real p, Real friction) {
    SymTensor<2, Real> s = SymTensor<2, Real>::isotropic(-p);
    s.xy = m.yield_strength(s, friction);
    return s;
}

} // namespace

template <class Real>
class DruckerPragerTest : public ::testing::Test {};
TYPED_TEST_SUITE(DruckerPragerTest, granval::sph::test::Precisions);

TYPED_TEST(DruckerPragerTest, ModuliAndYieldSlopeFollowEquationsTwoAndFive) {
    using Real = TypeParam;
    const auto m = table_one<Real>();
    EXPECT_NEAR(m.bulk_modulus(), Real(125e6), eps<Real>(8) * Real(125e6));         // E / (3 (1 - 2 nu))
    EXPECT_NEAR(m.shear_modulus(), Real(150e6 / 2.6), eps<Real>(8) * Real(57.7e6)); // E / (2 (1 + nu))
    const double t = std::tan(25.0 * std::numbers::pi / 180.0);
    EXPECT_NEAR(double(DruckerPrager<Real>::yield_slope(m.friction_angle)), t / std::sqrt(9.0 + 12.0 * t * t),
                double(eps<Real>(8)));
    EXPECT_NEAR(double(DruckerPrager<Real>::yield_slope(m.friction_angle)), 0.136858, 1e-6);
    const auto c = table_one<Real>(0, Real(1000));
    EXPECT_NEAR(double(c.cohesion_intercept(c.friction_angle)), 3000.0 / std::sqrt(9.0 + 12.0 * t * t), 1e-3);
}

TYPED_TEST(DruckerPragerTest, ElasticLoadingIsHookeIncludingOutOfPlaneStress) {
    using Real = TypeParam;
    const auto m = table_one<Real>();
    const SymTensor<2, Real> s0 = SymTensor<2, Real>::isotropic(Real(-1e4));
    const Real dt = Real(1e-4);
    const auto L = gradient<Real>(Real(1e-3), Real(2e-4), Real(2e-4), Real(-5e-4));
    const StressUpdate<Real> r = m.update(s0, L, dt);
    // Plane-strain Hooke with Lame constants written out independently of the model's K, G.
    const double E = 150e6, nu = 0.3;
    const double lame = E * nu / ((1 + nu) * (1 - 2 * nu)), G = E / (2 * (1 + nu));
    const double exx = 1e-3 * 1e-4, eyy = -5e-4 * 1e-4, exy = 2e-4 * 1e-4;
    const double tol = 1e-9 * 1e4 + double(eps<Real>(64)) * 1e4;
    EXPECT_NEAR(double(r.stress.xx - s0.xx), (lame + 2 * G) * exx + lame * eyy, tol);
    EXPECT_NEAR(double(r.stress.yy - s0.yy), lame * exx + (lame + 2 * G) * eyy, tol);
    EXPECT_NEAR(double(r.stress.zz - s0.zz), lame * (exx + eyy), tol);
    EXPECT_NEAR(double(r.stress.xy - s0.xy), 2 * G * exy, tol);
    EXPECT_FALSE(r.yielded);
    EXPECT_EQ(r.plastic_multiplier, Real(0));
    EXPECT_EQ(r.plastic_shear_strain, Real(0));
    EXPECT_EQ(r.plastic_volumetric_strain, Real(0));
}

TYPED_TEST(DruckerPragerTest, TrialStateBeyondTheConeReturnsOntoIt) {
    using Real = TypeParam;
    for (const Real psi : {Real(0), Real(10)}) {
        const auto m = table_one<Real>(psi);
        const SymTensor<2, Real> s0 = SymTensor<2, Real>::isotropic(Real(-1e4));
        // A shear strain of 1e-3 in one step: an elastic trial of 1.2e5 Pa against a strength of 4.1e3 Pa.
        const StressUpdate<Real> r = m.update(s0, gradient<Real>(0, 1, 1, 0), Real(1e-3));
        const Real sqrt_J2 = std::sqrt(second_deviatoric_invariant(r.stress));
        EXPECT_TRUE(r.yielded);
        EXPECT_GT(r.plastic_multiplier, Real(0));
        EXPECT_NEAR(sqrt_J2, m.yield_strength(r.stress, m.friction_angle), eps<Real>(64) * sqrt_J2);
        EXPECT_GT(r.plastic_shear_strain, Real(0));
        if (psi == Real(0)) {
            EXPECT_NEAR(first_invariant(r.stress), Real(-3e4), eps<Real>(64) * Real(3e4));
        }
    }
    // Bui et al. 2008's radial scaling alone: I1 kept, deviator direction kept, sqrt(J2) onto the cone.
    const auto m = table_one<Real>();
    const SymTensor<2, Real> out{-3e4, -1e4, -2e4, 5e3};
    const Regularised<Real> g = m.regularise(out, m.friction_angle);
    EXPECT_TRUE(g.scaled);
    EXPECT_FALSE(g.at_apex);
    EXPECT_NEAR(first_invariant(g.stress), first_invariant(out), eps<Real>(64) * Real(6e4));
    EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(g.stress)), m.yield_strength(out, m.friction_angle),
                eps<Real>(64) * Real(1e4));
    EXPECT_NEAR(deviator(g.stress).xy / deviator(g.stress).xx, deviator(out).xy / deviator(out).xx,
                eps<Real>(64));
}

TYPED_TEST(DruckerPragerTest, RigidRotationKeepsInvariantsAndTurnsTheStress) {
    using Real = TypeParam;
    const auto m = table_one<Real>();
    const SymTensor<2, Real> s0{-2e4, -1e4, Real(-1.2e4), 1e3}; // inside the cone
    ASSERT_LT(m.yield_function(s0, m.friction_angle), Real(0));
    const Real Omega = Real(2), dt = Real(1e-3);
    SymTensor<2, Real> s = s0;
    for (int n = 0; n < 500; ++n) {
        const StressUpdate<Real> r = m.update(s, gradient<Real>(0, -Omega, Omega, 0), dt);
        EXPECT_FALSE(r.yielded);
        s = r.stress;
    }
    EXPECT_NEAR(first_invariant(s), first_invariant(s0), eps<Real>(4000) * Real(4.2e4));
    EXPECT_NEAR(second_deviatoric_invariant(s) / second_deviatoric_invariant(s0), Real(1), eps<Real>(4000));
    // Turned by 1 rad: the in-plane principal axis at 0.5 atan2(2 xy, xx - yy), modulo pi.
    const Real a0 = principal_angle(s0), a1 = principal_angle(s);
    EXPECT_NEAR(std::remainder(a1 - a0 - Real(1), std::numbers::pi_v<Real>), Real(0), eps<Real>(4000));
}

TYPED_TEST(DruckerPragerTest, PositiveDilatancyDilatesZeroDoesNot) {
    using Real = TypeParam;
    auto m = table_one<Real>();
    m.potential = PlasticPotential::eq3; // the volume rate below is Eq. (3)'s as printed
    const Real p = Real(1e4), dt = Real(1e-5), shear = Real(1);
    const auto L = gradient<Real>(0, shear, shear, 0); // loads the on-cone shear stress further
    for (const Real psi_deg : {Real(0), Real(10)}) {
        const FlowAngles<Real> a{m.friction_angle, radians(psi_deg)};
        const SymTensor<2, Real> s0 = on_cone(m, p, a.friction);
        const StressUpdate<Real> r = m.update(s0, L, dt, a);
        EXPECT_TRUE(r.yielded);
        // The implicit corrector reduces to Eq. (6) times dt for a state on the cone.
        const Real lambda_dot = m.plastic_multiplier_rate(s0, strain_rate(L), a);
        EXPECT_NEAR(r.plastic_multiplier, lambda_dot * dt, Real(1e-3) * lambda_dot * dt);
        EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(r.stress)), m.yield_strength(r.stress, a.friction),
                    eps<Real>(64) * p);
        if (psi_deg > 0) {
            // Eq. (3): plastic volumetric strain rate 9 lambda_dot sin(psi) > 0, and under no total volume
            // change the skeleton's pressure rises (dilatancy hardening).
            EXPECT_GT(r.plastic_volumetric_strain, Real(0));
            EXPECT_NEAR(r.plastic_volumetric_strain, Real(9) * std::sin(a.dilatancy) * r.plastic_multiplier,
                        Real(1e-3) * r.plastic_volumetric_strain);
            EXPECT_GT(mean_pressure(r.stress), p);
        } else {
            EXPECT_NEAR(r.plastic_volumetric_strain, Real(0), eps<Real>(64) * r.plastic_shear_strain);
            EXPECT_NEAR(mean_pressure(r.stress), p, eps<Real>(64) * p);
        }
    }
}

TYPED_TEST(DruckerPragerTest, PlasticPotentialSetsTheDilationPerUnitShear) {
    // Plastic volume strain over the shear strain of Eq. (8) (sqrt(J2) of the plastic strain increment):
    // 18 sin(psi) for Eq. (3) as printed, tan(psi) for the eq8 potential, for dilation and compaction alike;
    // both land on the cone.
    using Real = TypeParam;
    const Real p = Real(1e4), dt = Real(1e-5);
    const auto L = gradient<Real>(0, 1, 1, 0);
    for (const PlasticPotential form : {PlasticPotential::eq3, PlasticPotential::eq8}) {
        auto m = table_one<Real>();
        m.potential = form;
        for (const Real psi_deg : {Real(4.58), Real(-6.84)}) {
            const FlowAngles<Real> a{m.friction_angle + radians(psi_deg), radians(psi_deg)};
            const StressUpdate<Real> r = m.update(on_cone(m, p, a.friction), L, dt, a);
            ASSERT_GT(r.plastic_multiplier, Real(0));
            const Real expected =
                form == PlasticPotential::eq3 ? Real(18) * std::sin(a.dilatancy) : std::tan(a.dilatancy);
            EXPECT_NEAR(r.plastic_volumetric_strain / r.plastic_shear_strain, expected,
                        Real(2e-3) * std::abs(expected))
                << "psi = " << psi_deg << " deg";
            EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(r.stress)),
                        m.yield_strength(r.stress, a.friction), eps<Real>(64) * p);
        }
    }
}

TYPED_TEST(DruckerPragerTest, NegativeDilatancyCompactsAndAnUndefinedFlowRuleFallsBackToScaling) {
    using Real = TypeParam;
    auto m = table_one<Real>();
    m.potential = PlasticPotential::eq3; // Eq. (3) as printed: its corrector breaks down below -7.18 deg
    const Real p = Real(1e4), dt = Real(1e-5);
    const auto L = gradient<Real>(0, 1, 1, 0);
    // Loose packing of Table I under the dilatancy model: theta + psi = 18.16 deg, psi = -6.84 deg.
    const FlowAngles<Real> loose{radians(Real(25 - 6.8428)), radians(Real(-6.8428))};
    const StressUpdate<Real> r = m.update(on_cone(m, p, loose.friction), L, dt, loose);
    EXPECT_GT(r.plastic_multiplier, Real(0));
    EXPECT_LT(r.plastic_volumetric_strain, Real(0)); // compaction
    EXPECT_LT(mean_pressure(r.stress), p);           // the skeleton unloads at constant volume
    EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(r.stress)), m.yield_strength(r.stress, loose.friction),
                eps<Real>(64) * p);
    // psi = -30 deg makes 27 alpha K sin(psi) + G < 0: Eq. (6) has no meaning; the radial scaling of Bui et
    // al. 2008 alone keeps the state on the cone (no flow-rule volume change).
    const FlowAngles<Real> extreme{m.friction_angle, radians(Real(-30))};
    const StressUpdate<Real> x = m.update(on_cone(m, p, extreme.friction), L, dt, extreme);
    EXPECT_EQ(m.plastic_multiplier_rate(on_cone(m, p, extreme.friction), strain_rate(L), extreme), Real(0));
    EXPECT_EQ(x.plastic_multiplier, Real(0));
    EXPECT_TRUE(x.yielded);
    EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(x.stress)),
                m.yield_strength(x.stress, extreme.friction), eps<Real>(64) * p);
    EXPECT_NEAR(mean_pressure(x.stress), p, eps<Real>(64) * p);
    // The eq8 potential keeps a positive denominator there: the corrector compacts and lands on the cone.
    m.potential = PlasticPotential::eq8;
    ASSERT_GT(m.plastic_modulus(extreme), Real(0));
    const StressUpdate<Real> y = m.update(on_cone(m, p, extreme.friction), L, dt, extreme);
    EXPECT_GT(y.plastic_multiplier, Real(0));
    EXPECT_LT(y.plastic_volumetric_strain, Real(0));
    EXPECT_NEAR(std::sqrt(second_deviatoric_invariant(y.stress)),
                m.yield_strength(y.stress, extreme.friction), eps<Real>(64) * p);
}

TYPED_TEST(DruckerPragerTest, CohesionlessSoilCarriesNoTension) {
    using Real = TypeParam;
    const auto m = table_one<Real>();
    // Isotropic tension, and a tensile state with shear: both land on the apex, zero stress for c = 0.
    for (const SymTensor<2, Real> tensile :
         {SymTensor<2, Real>::isotropic(Real(1e3)), SymTensor<2, Real>{2e3, -5e2, 0, 8e2}}) {
        const StressUpdate<Real> r = m.update(tensile, VelocityGradient<2, Real>{}, Real(1e-4));
        EXPECT_TRUE(r.at_apex);
        EXPECT_TRUE(r.yielded);
        EXPECT_EQ(r.stress, (SymTensor<2, Real>{}));
        EXPECT_LE(first_invariant(r.stress), Real(0));
        EXPECT_GT(r.plastic_volumetric_strain, Real(0)); // opening: the tension cut dilates
    }
    // Pulling a stress-free soil apart keeps it stress free.
    const StressUpdate<Real> pulled = m.update(SymTensor<2, Real>{}, gradient<Real>(1, 0, 0, 1), Real(1e-4));
    EXPECT_EQ(pulled.stress, (SymTensor<2, Real>{}));
    // With cohesion the apex sits at I1 = k_c / alpha > 0.
    const auto c = table_one<Real>(0, Real(1000));
    const Regularised<Real> g = c.regularise(SymTensor<2, Real>::isotropic(Real(1e5)), c.friction_angle);
    EXPECT_TRUE(g.at_apex);
    const Real apex =
        c.cohesion_intercept(c.friction_angle) / DruckerPrager<Real>::yield_slope(c.friction_angle);
    EXPECT_NEAR(first_invariant(g.stress), apex, eps<Real>(16) * apex);
    EXPECT_EQ(second_deviatoric_invariant(g.stress), Real(0));
    // A compressive state inside the cone is untouched.
    const SymTensor<2, Real> inside = SymTensor<2, Real>::isotropic(Real(-1e4));
    EXPECT_EQ(m.regularise(inside, m.friction_angle).stress, inside);
}

TEST(DruckerPragerRate, UpdateAndStressRateAreTheSameEquations) {
    // (update - sigma)/dt tends to Eq. (4)'s rate: elastic with spin, and plastic on the cone with psi > 0.
    const auto m = table_one<double>(10);
    const auto L = gradient<double>(2e-3, 5e-3, -1e-3, -1e-3);
    const SymTensor<2, double> elastic{-2e4, -1e4, -1.2e4, 1e3};
    const SymTensor<2, double> plastic = on_cone(m, 1e4, m.friction_angle);
    for (const auto& s : {elastic, plastic}) {
        const double dt = 1e-9;
        const SymTensor<2, double> fd = (m.update(s, L, dt).stress - s) * (1.0 / dt);
        const SymTensor<2, double> rate = m.stress_rate(s, L);
        const double scale = std::sqrt(double_contraction(rate, rate));
        EXPECT_NEAR(fd.xx, rate.xx, 1e-4 * scale);
        EXPECT_NEAR(fd.yy, rate.yy, 1e-4 * scale);
        EXPECT_NEAR(fd.zz, rate.zz, 1e-4 * scale);
        EXPECT_NEAR(fd.xy, rate.xy, 1e-4 * scale);
    }
    EXPECT_GT(m.plastic_multiplier_rate(plastic, strain_rate(L), m.angles()), 0.0);
    EXPECT_EQ(m.plastic_multiplier_rate(elastic, strain_rate(L), m.angles()), 0.0);
}

TYPED_TEST(DruckerPragerTest, GeostaticStressIsBuoyantWeightWithKZero) {
    using Real = TypeParam;
    const auto m = table_one<Real>();
    const Real depth = Real(0.08);
    const Real gamma = buoyant_unit_weight(Real(2500), Real(1000), Real(0.55), Real(9.81));
    EXPECT_NEAR(gamma, Real(8093.25), eps<Real>(16) * Real(8093.25));
    const SymTensor<2, Real> s = m.geostatic_stress(depth, gamma);
    EXPECT_NEAR(s.yy, Real(-647.46), eps<Real>(16) * Real(647.46));
    EXPECT_NEAR(s.xx, Real(0.3 / 0.7) * s.yy, eps<Real>(16) * Real(647.46));
    EXPECT_NEAR(s.zz, Real(0.3) * (s.xx + s.yy), eps<Real>(16) * Real(647.46));
    EXPECT_EQ(s.xy, Real(0));
    EXPECT_EQ(m.geostatic_stress(Real(0), gamma), (SymTensor<2, Real>{}));
    // Dry: the full weight of the grains.
    EXPECT_NEAR(buoyant_unit_weight(Real(2500), Real(0), Real(0.6), Real(9.81)), Real(14715),
                eps<Real>(16) * Real(14715));
    // Reported finding: this K0 state lies outside the theta = 25 deg cone (ratio 1.298), so an initial state
    // built from it yields on the first step unless it is regularised first.
    const Real ratio = std::sqrt(second_deviatoric_invariant(s)) / m.yield_strength(s, m.friction_angle);
    EXPECT_NEAR(ratio, Real(1.29804), Real(1e-4));
    const SymTensor<2, Real> fixed = m.regularise(s, m.friction_angle).stress;
    EXPECT_LE(m.yield_function(fixed, m.friction_angle), eps<Real>(64) * Real(647.46));
}

TYPED_TEST(DruckerPragerTest, BadParametersNameTheirKey) {
    using Real = TypeParam;
    using DP = DruckerPrager<Real>;
    const typename DP::Input ok{
        .youngs_modulus = Real(150e6), .poisson_ratio = Real(0.3), .friction_angle = radians(Real(25))};
    EXPECT_NO_THROW((void)DP::from(ok));
    for (const Real theta : {Real(0), Real(90), Real(95), Real(-5), std::numeric_limits<Real>::quiet_NaN()}) {
        auto in = ok;
        in.friction_angle = radians(theta);
        EXPECT_ERROR_NAMES(DP::from(in), "soil.friction_angle");
    }
    for (const Real nu : {Real(0), Real(0.5), Real(0.7)}) {
        auto in = ok;
        in.poisson_ratio = nu;
        EXPECT_ERROR_NAMES(DP::from(in), "soil.poisson_ratio");
    }
    for (const Real E : {Real(0), Real(-1)}) {
        auto in = ok;
        in.youngs_modulus = E;
        EXPECT_ERROR_NAMES(DP::from(in), "soil.youngs_modulus");
    }
    auto cohesive = ok;
    cohesive.cohesion = Real(-1);
    EXPECT_ERROR_NAMES(DP::from(cohesive), "soil.cohesion");
    for (const Real psi : {Real(-1), Real(30)}) {
        auto in = ok;
        in.dilatancy_angle = radians(psi);
        EXPECT_ERROR_NAMES(DP::from(in), "soil.dilatancy_angle");
    }
    // The message gives the value and the range too.
    auto in = ok;
    in.poisson_ratio = Real(0.5);
    EXPECT_EQ(granval::sph::test::error_of([&] { (void)DP::from(in); }),
              "soil.poisson_ratio = 0.5 is outside the accepted range (0, 0.5)");
}
