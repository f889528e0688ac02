// Darcy drag (Eqs. 13-15 of Wang et al. 2017): the drag coefficient, Kozeny-Carman for Table I, and the
// exact relaxation of the relative velocity (momentum conserved, the exponential reproduced, stable for any
// step).
#include "granval/sph/models/darcy_drag.hpp"
#include "model_test_util.hpp"

#include <cmath>
#include <limits>
#include <vector>

using namespace granval::sph;
using granval::sph::test::eps;

template <class Real>
class Drag : public ::testing::Test {};
TYPED_TEST_SUITE(Drag, granval::sph::test::Precisions);

namespace {
// Table I, immersed loose packing: partial densities phi rho~ (kg/m^3).
constexpr double rho_s = 0.55 * 2500.0, rho_l = 0.45 * 1000.0, g = 9.81;
} // namespace

TYPED_TEST(Drag, CoefficientUsesThePartialSpecificWeight) {
    using Real = TypeParam;
    const auto water = DarcyDrag<Real>::from(Real(5e-4));
    // C_d = phi_l (phi_l rho~_l g) / k = 0.45^2 * 1000 * 9.81 / 5e-4
    EXPECT_NEAR(water.coefficient(Real(0.45), Real(1000), Real(g)), Real(3.97305e6),
                Real(1e-5) * Real(3.97305e6));
    const auto glycerine = DarcyDrag<Real>::from(Real(5e-5));
    const Real Cd = glycerine.coefficient(Real(0.45), Real(1000), Real(g));
    // Relaxation time ~8.5 us: shorter than ~3.4 paper steps of 2.5 us, why the drag is relaxed exactly.
    EXPECT_NEAR(drag_relaxation_time(Real(rho_s), Real(rho_l), Cd), Real(8.534e-6), Real(1e-8));
}

TEST(DragKozenyCarman, TableOneNumbersDifferFromThePapersK) {
    // Eq. (15) with d = 300 um, rho~_l = 1000 kg/m^3, g = 9.81 m/s^2 (the glycerine solution's density is
    // not given; 1000 is used for it too). The paper says its k = 5e-4 / 5e-5 m/s were "estimated using
    // (15)"; Eq. (15) gives 2 to 3.5 times more for water, and its water/solution ratio 10 is not mu's 12.
    const double d = 300e-6;
    EXPECT_NEAR(kozeny_carman_permeability(0.55, d), 1.80744e-10, 1e-15);
    EXPECT_NEAR(kozeny_carman_permeability(0.60, d), 1.06667e-10, 1e-15);
    const double loose_water = kozeny_carman_conductivity(0.55, d, 1000.0, 1e-3, g);
    const double dense_water = kozeny_carman_conductivity(0.60, d, 1000.0, 1e-3, g);
    const double loose_glycerine = kozeny_carman_conductivity(0.55, d, 1000.0, 1.2e-2, g);
    const double dense_glycerine = kozeny_carman_conductivity(0.60, d, 1000.0, 1.2e-2, g);
    EXPECT_NEAR(loose_water, 1.77310e-3, 1e-8);
    EXPECT_NEAR(dense_water, 1.04640e-3, 1e-8);
    EXPECT_NEAR(loose_glycerine, 1.47758e-4, 1e-9);
    EXPECT_NEAR(dense_glycerine, 8.72000e-5, 1e-9);
    EXPECT_GT(dense_water / 5e-4, 2.0);
    EXPECT_GT(loose_water / 5e-4, 3.5);
}

TYPED_TEST(Drag, ExactRelaxationConservesMomentumAndReproducesTheExponential) {
    using Real = TypeParam;
    const Vec<2, Real> vs{{Real(0.1), Real(-0.2)}}, vl{{Real(1), Real(-0.5)}};
    const Real Cd = DarcyDrag<Real>::from(Real(5e-5)).coefficient(Real(0.45), Real(1000), Real(g));
    const Real tau = drag_relaxation_time(Real(rho_s), Real(rho_l), Cd);
    for (const Real dt : {Real(1e-7), Real(2.5e-6), Real(1e-4), Real(1)}) {
        const DragExchange<2, Real> x = relax_relative_velocity(vs, vl, Real(rho_s), Real(rho_l), Cd, dt);
        const Vec<2, Real> ws = vs + x.solid_velocity_change, wl = vl + x.fluid_velocity_change;
        for (int k = 0; k < 2; ++k) {
            // Equal and opposite momentum changes, to round-off of the momenta involved.
            const Real Ps = Real(rho_s) * x.solid_velocity_change[k],
                       Pl = Real(rho_l) * x.fluid_velocity_change[k];
            EXPECT_NEAR(Ps + Pl, Real(0), eps<Real>(8) * std::abs(Ps));
            EXPECT_NEAR(Ps, x.momentum_to_solid[k], eps<Real>(8) * std::abs(Ps));
            // w(dt) = w(0) exp(-dt / tau), no overshoot or sign flip however large dt / tau (beyond the
            // round-off of adding the changes to the velocities, a few eps of |v|).
            const Real w0 = vl[k] - vs[k], w1 = wl[k] - ws[k];
            EXPECT_NEAR(w1, w0 * std::exp(-dt / tau), eps<Real>(16) * std::abs(w0));
            EXPECT_GE(w1 / w0, -eps<Real>(16));
            EXPECT_LE(std::abs(w1), std::abs(w0));
            // The solid is pulled towards the fluid.
            EXPECT_GE(x.solid_velocity_change[k] * w0, Real(0));
        }
    }
    // Many small steps compose to one large one (exact, not an Euler step).
    Vec<2, Real> s = vs, l = vl;
    for (int n = 0; n < 100; ++n) {
        const auto x = relax_relative_velocity(s, l, Real(rho_s), Real(rho_l), Cd, Real(1e-7));
        s += x.solid_velocity_change, l += x.fluid_velocity_change;
    }
    const auto once = relax_relative_velocity(vs, vl, Real(rho_s), Real(rho_l), Cd, Real(1e-5));
    EXPECT_NEAR(s[0], vs[0] + once.solid_velocity_change[0], eps<Real>(256));
    EXPECT_NEAR(l[1], vl[1] + once.fluid_velocity_change[1], eps<Real>(256));
}

TYPED_TEST(Drag, RelaxedFractionSeriesMatchesExpm1ToTwoUlp) {
    using Real = TypeParam;
    // Reference -expm1(-x) in long double (x87 extended on x86-64, at least double elsewhere), rounded once.
    auto reference = [](Real x) { return static_cast<Real>(-std::expm1(-static_cast<long double>(x))); };
    std::vector<Real> xs{Real(0),     std::numeric_limits<Real>::denorm_min(),
                         Real(1e-30), Real(1e-12),
                         Real(1e-6),  kRelaxedSeriesBound<Real>};
    for (int i = 1; i < 20000; ++i) // dense over (0, bound]: the benchmark case has x ~ 1e-2, glycerine ~ 0.3
        xs.push_back(kRelaxedSeriesBound<Real> * Real(i) / Real(20000));
    for (const Real x : xs) {
        const Real series = relaxed_fraction_series(x), ref = reference(x);
        EXPECT_NEAR(series, ref, eps<Real>(2) * ref) << "x = " << x;
        EXPECT_EQ(relaxed_fraction(x), series);
    }
    // Above the bound the library expm1, continuous at the switch to round-off; always in [0, 1].
    for (const Real x : {Real(0.5001), Real(1), Real(30), Real(1e30)}) {
        EXPECT_NEAR(relaxed_fraction(x), reference(x), eps<Real>(2) * reference(x)) << "x = " << x;
        EXPECT_LE(relaxed_fraction(x), Real(1));
    }
}

TYPED_TEST(Drag, HugeStepEndsAtTheMixtureVelocity) {
    using Real = TypeParam;
    const Vec<2, Real> vs{{Real(0), Real(0)}}, vl{{Real(2), Real(-1)}};
    const auto x = relax_relative_velocity(vs, vl, Real(rho_s), Real(rho_l), Real(4e7), Real(10));
    const Real m = Real(rho_s + rho_l);
    for (int k = 0; k < 2; ++k) {
        const Real mixture = (Real(rho_s) * vs[k] + Real(rho_l) * vl[k]) / m;
        EXPECT_NEAR(vs[k] + x.solid_velocity_change[k], mixture, eps<Real>(16));
        EXPECT_NEAR(vl[k] + x.fluid_velocity_change[k], mixture, eps<Real>(16));
    }
}

TEST(DragParameters, NonPositiveConductivityNamesItsKey) {
    EXPECT_NO_THROW((void)DarcyDrag<double>::from(5e-4));
    for (const double k : {0.0, -5e-4, std::nan("")})
        EXPECT_ERROR_NAMES(DarcyDrag<double>::from(k), "fluid.hydraulic_conductivity");
    EXPECT_ERROR_NAMES(DarcyDrag<float>::from(0.0f), "fluid.hydraulic_conductivity");
}
