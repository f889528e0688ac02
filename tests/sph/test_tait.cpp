#include "granval/sph/models/tait.hpp"

#include <gtest/gtest.h>

using granval::sph::TaitEquationOfState;

TEST(Tait, ZeroPressureAtReferenceDensityAndInverse) {
    const TaitEquationOfState<double> eos{1000.0, 20.0, 7.0};
    EXPECT_DOUBLE_EQ(eos.pressure(1000.0), 0.0);
    for (double p : {-1000.0, 0.0, 10.0, 981.0, 1e5}) EXPECT_NEAR(eos.pressure(eos.density(p)), p, 1e-9 * std::max(1.0, std::abs(p)));
    EXPECT_DOUBLE_EQ(eos.stiffness(), 20.0 * 20.0 * 1000.0 / 7.0);
}

TEST(Tait, SoundSpeedIsTheSlopeOfTheEquationOfState) {
    const TaitEquationOfState<double> eos{1000.0, 15.0, 7.0};
    for (double rho : {1000.0, 1010.0}) {
        const double e = 1e-4;
        const double dpdrho = (eos.pressure(rho + e) - eos.pressure(rho - e)) / (2 * e);
        EXPECT_NEAR(std::sqrt(dpdrho), eos.local_sound_speed(rho), 1e-6);
    }
    EXPECT_DOUBLE_EQ(eos.local_sound_speed(1000.0), 15.0);
}

TEST(Tait, HydrostaticDensityIncreasesWithDepth) {
    const TaitEquationOfState<float> eos{1000.0f, 14.0f, 7.0f};
    EXPECT_GT(eos.density(981.0f), eos.density(490.0f));
    // to first order rho = rho0 (1 + p / (rho0 c0^2)); the second-order term is -(gamma-1)/2 (p/(rho0 c0^2))^2 rho0
    EXPECT_NEAR(eos.density(981.0f), 1000.0f * (1.0f + 981.0f / (1000.0f * 14.0f * 14.0f)), 0.1f);
}

TEST(Tait, TheProductsForGammaSevenAgreeWithPow) {
    const TaitEquationOfState<double> seven{1000.0, 30.0, 7.0};
    TaitEquationOfState<double> near_seven = seven;
    near_seven.gamma = 7.0 * (1.0 + 1e-12); // takes std::pow
    for (double rho = 950.0; rho <= 1050.0; rho += 0.37)
        EXPECT_NEAR(seven.pressure(rho), near_seven.pressure(rho), 1e-8 * seven.stiffness()) << "rho " << rho;
}
