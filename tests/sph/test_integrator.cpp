// The integrator on ODEs with known solutions: second order, and bounded (symplectic) for oscillations.
#include "granval/sph/base/integrator.hpp"

#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace granval::sph;
using Int = KickDriftKick<2, double>;

namespace {
// x'' = -w^2 x advanced with the same kick/drift calls the solver makes.
double oscillator_error(double w, double dt, double t_end) {
    ParticleSet<2, double> s;
    s.add(Vec<2, double>{{1.0, 0.0}}, 1.0, 1.0, 0);
    s.a[0][0] = -w * w * s.x[0][0];
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int n = 0; n < steps; ++n) {
        Int::kick(s, 0.5 * dt);
        Int::drift_positions(s, dt);
        s.a[0][0] = -w * w * s.x[0][0];
        Int::kick(s, 0.5 * dt);
    }
    return std::abs(s.x[0][0] - std::cos(w * t_end));
}

// The acoustic pair of WCSPH, reduced to one mode: rho' = -k v (continuity), v' = k rho (pressure).
// Solution: rho = cos(k t), v = sin(k t). Density drifted, velocity kicked, as in the solver.
std::pair<double, double> acoustic_mode(double k, double dt, double t_end) {
    ParticleSet<2, double> s;
    s.add(Vec<2, double>{{0.0, 0.0}}, 1.0, 1.0, 0);
    s.a[0][0] = k * s.rho[0];
    const int steps = static_cast<int>(std::lround(t_end / dt));
    double max_energy = 0.0;
    for (int n = 0; n < steps; ++n) {
        Int::kick(s, 0.5 * dt);
        s.drho[0] = -k * s.v[0][0];
        Int::drift_density(s, dt);
        s.a[0][0] = k * s.rho[0];
        Int::kick(s, 0.5 * dt);
        max_energy = std::max(max_energy, s.rho[0] * s.rho[0] + s.v[0][0] * s.v[0][0]);
    }
    return {std::abs(s.rho[0] - std::cos(k * t_end)), max_energy};
}
} // namespace

TEST(KickDriftKick, SecondOrderOnTheHarmonicOscillator) {
    const double e1 = oscillator_error(2.0, 0.01, 5.0);
    const double e2 = oscillator_error(2.0, 0.005, 5.0);
    const double order = std::log2(e1 / e2);
    EXPECT_NEAR(order, 2.0, 0.1) << e1 << " " << e2;
}

TEST(KickDriftKick, SecondOrderOnTheAcousticModeWithDensityDrift) {
    const double e1 = acoustic_mode(3.0, 0.01, 4.0).first;
    const double e2 = acoustic_mode(3.0, 0.005, 4.0).first;
    EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1) << e1 << " " << e2;
}

TEST(KickDriftKick, AcousticModeStaysBoundedOverLongRunsNearTheStabilityLimit) {
    // k dt = 1.8 (limit 2): energy bounded for 2e4 steps. A Heun predictor-corrector grows as
    // (1 + (k dt)^4 / 4)^(n/2) and would overflow here.
    const auto [err, max_energy] = acoustic_mode(1.0, 1.8, 3.6e4);
    (void)err;
    EXPECT_LT(max_energy, 10.0);
}

namespace {
// x'' = -w^2 x (w = 2) from x = 1, v = 0, with a density that follows rho' = rate(x, rho) from rho = 0,
// advanced as WaterSolver does: the rate at the drift's end point x_{n+1}, or at its midpoint x_{n+1} - dt/2
// v_{n+1/2} (shift_x), with rho_n or with rho_n + dt/2 drho_{n-1/2} (shift_rho; ShiftedField both). Returns
// rho(t_end).
template <class Rate>
double drifted_density(bool shift_x, bool shift_rho, double dt, double t_end, Rate rate) {
    const double w = 2.0;
    ParticleSet<2, double> s;
    s.add(Vec<2, double>{{1.0, 0.0}}, 0.0, 1.0, 0);
    s.a[0][0] = -w * w * s.x[0][0];
    std::array<std::vector<double>, 2> scratch;
    std::vector<double> rho_scratch;
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int n = 0; n < steps; ++n) {
        Int::kick(s, 0.5 * dt);
        Int::drift_positions(s, dt);
        {
            const ShiftedField x(s.x, s.v, shift_x ? -0.5 * dt : 0.0, scratch);
            const ShiftedField rho(s.rho, s.drho, shift_rho ? 0.5 * dt : 0.0, rho_scratch);
            s.drho[0] = rate(s.x[0][0], s.rho[0]);
        }
        Int::drift_density(s, dt);
        s.a[0][0] = -w * w * s.x[0][0];
        Int::kick(s, 0.5 * dt);
    }
    return s.rho[0];
}

// A position-dependent rate, as the continuity equation's grad W makes it: rho' = x^2, so rho = t/2 +
// sin(2 w t) / (4 w).
double position_dependent_rate_error(bool midpoint, double dt, double t_end) {
    const double rho = drifted_density(midpoint, false, dt, t_end, [](double x, double) { return x * x; });
    return std::abs(rho - (t_end / 2.0 + std::sin(2.0 * 2.0 * t_end) / (4.0 * 2.0)));
}

// A rate that depends on rho as well, as the delta-SPH diffusion makes it: rho' = x^2 - rho, at the midpoint
// x.
double density_dependent_rate(bool shift_rho, double dt, double t_end) {
    return drifted_density(true, shift_rho, dt, t_end, [](double x, double rho) { return x * x - rho; });
}

// A damped oscillator, as the viscous terms make the acceleration depend on v: x'' = -w^2 x - c x'. The
// acceleration takes v_{n+1/2} or the prediction v_{n+1/2} + dt/2 a_n (ShiftedField, as WaterSolver does).
double damped_oscillator_error(bool predicted, double dt, double t_end) {
    const double w = 2.0, c = 0.5;
    ParticleSet<2, double> s;
    s.add(Vec<2, double>{{1.0, 0.0}}, 1.0, 1.0, 0);
    s.a[0][0] = -w * w * s.x[0][0];
    std::array<std::vector<double>, 2> scratch;
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int n = 0; n < steps; ++n) {
        Int::kick(s, 0.5 * dt);
        Int::drift_positions(s, dt);
        {
            const ShiftedField v(s.v, s.a, predicted ? 0.5 * dt : 0.0, scratch);
            const double a = -w * w * s.x[0][0] - c * s.v[0][0];
            s.a[0][0] = a; // written inside the scope: the swap restores v, not a
        }
        Int::kick(s, 0.5 * dt);
    }
    const double wd = std::sqrt(w * w - c * c / 4.0);
    const double exact =
        std::exp(-c * t_end / 2.0) * (std::cos(wd * t_end) + c / (2.0 * wd) * std::sin(wd * t_end));
    return std::abs(s.x[0][0] - exact);
}
} // namespace

// Against a run of 64 times smaller steps.
TEST(KickDriftKick, DensityDependentRateIsSecondOrderOnlyWithTheMidpointDensity) {
    const double ref = density_dependent_rate(true, 0.01 / 64.0, 5.0);
    const double with1 = std::abs(density_dependent_rate(true, 0.01, 5.0) - ref);
    const double with2 = std::abs(density_dependent_rate(true, 0.005, 5.0) - ref);
    const double without1 = std::abs(density_dependent_rate(false, 0.01, 5.0) - ref);
    const double without2 = std::abs(density_dependent_rate(false, 0.005, 5.0) - ref);
    EXPECT_NEAR(std::log2(without1 / without2), 1.0, 0.15) << without1 << " " << without2;
    EXPECT_NEAR(std::log2(with1 / with2), 2.0, 0.15) << with1 << " " << with2;
}

TEST(ShiftedField, HoldsTheShiftedValuesWhileAliveAndRestoresThem) {
    std::vector<double> rho{1.0, 2.0}, drho{10.0, -10.0}, scratch;
    std::array<std::vector<double>, 2> x{{{0.0, 1.0}, {2.0, 3.0}}}, v{{{1.0, 1.0}, {-2.0, 4.0}}}, vscratch;
    {
        const ShiftedField r(rho, drho, 0.1, scratch);
        const ShiftedField p(x, v, -0.5, vscratch);
        EXPECT_DOUBLE_EQ(rho[0], 2.0);
        EXPECT_DOUBLE_EQ(rho[1], 1.0);
        EXPECT_DOUBLE_EQ(x[0][1], 0.5);
        EXPECT_DOUBLE_EQ(x[1][0], 3.0);
        EXPECT_DOUBLE_EQ(x[1][1], 1.0);
    }
    EXPECT_EQ(rho, (std::vector<double>{1.0, 2.0}));
    EXPECT_EQ(x[0], (std::vector<double>{0.0, 1.0}));
    EXPECT_EQ(x[1], (std::vector<double>{2.0, 3.0}));
}

TEST(KickDriftKick, PositionDependentDensityRateIsSecondOrderOnlyAtTheDriftsMidpoint) {
    const double end1 = position_dependent_rate_error(false, 0.01, 5.0);
    const double end2 = position_dependent_rate_error(false, 0.005, 5.0);
    const double mid1 = position_dependent_rate_error(true, 0.01, 5.0);
    const double mid2 = position_dependent_rate_error(true, 0.005, 5.0);
    EXPECT_NEAR(std::log2(end1 / end2), 1.0, 0.1) << end1 << " " << end2;
    EXPECT_NEAR(std::log2(mid1 / mid2), 2.0, 0.1) << mid1 << " " << mid2;
}

TEST(KickDriftKick, VelocityDependentForceIsSecondOrderOnlyOnThePredictedVelocity) {
    const double half1 = damped_oscillator_error(false, 0.01, 5.0);
    const double half2 = damped_oscillator_error(false, 0.005, 5.0);
    const double pred1 = damped_oscillator_error(true, 0.01, 5.0);
    const double pred2 = damped_oscillator_error(true, 0.005, 5.0);
    EXPECT_NEAR(std::log2(half1 / half2), 1.0, 0.1) << half1 << " " << half2;
    EXPECT_NEAR(std::log2(pred1 / pred2), 2.0, 0.1) << pred1 << " " << pred2;
}
