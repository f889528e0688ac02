// The assembled water solver on small cases with known answers.
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/solvers/water_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace granval;
using namespace granval::sph;

namespace {
/// A 5 cm x 10 cm water column released in a 0.3 m x 0.15 m tank, with extra lines for [sph].
CaseSpec small_dam_break(double dx, double end, const std::string& sph_extra = "") {
    const std::string toml =
        "[tank]\nlength = 0.3\nheight = 0.15\n[water]\ncolumn_length = 0.05\ncolumn_height = 0.1\n"
        "[sph]\ndx = " +
        config::format_real(dx) + "\n" + sph_extra + "[time]\nend = " + config::format_real(end) + "\n";
    return resolve_case(config::parse(case_schema(), toml, "db"));
}

/// The farthest fluid particle's x (m).
template <class Solver>
double front(const Solver& s) {
    double m = 0.0;
    for (std::size_t i = 0; i < s.fluid().size(); ++i)
        m = std::max(m, static_cast<double>(s.fluid().x[0][i]));
    return m;
}

CaseSpec tank_case(double level, double dx) {
    const std::string toml = "[tank]\nlength = 0.1\nheight = 0.1\n[water]\nlevel = " + config::format_real(level) +
                             "\n[sph]\ndx = " + config::format_real(dx) + "\n[time]\nend = 1.0\n";
    return resolve_case(config::parse(case_schema(), toml, "tank"));
}
} // namespace

TEST(WaterSolver, HydrostaticStateIsInDiscreteEquilibriumAtTheWalls) {
    // Water at rest: the SPH pressure gradient, walls included, must carry the weight. Only the
    // particle rows within one kernel support of the free surface (truncated kernel) are exempt.
    const double dx = 0.0025, level = 0.05;
    WaterSolver<2, double, WendlandC2<2, double>> solver(solver_inputs(tank_case(level, dx)));
    solver.initialise();
    const auto& f = solver.fluid();
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (f.x[1][i] > level - static_cast<double>(solver.kernel().support())) continue;
        const double a = std::hypot(f.a[0][i], f.a[1][i]);
        if (a > worst) worst = a, at = i;
    }
    EXPECT_LT(worst, 0.01 * 9.81) << "residual acceleration (m/s^2) of the worst particle, at (" << f.x[0][at] << ", "
                                  << f.x[1][at] << ")";
}

TEST(WaterSolver, MassIsConservedAndNothingMovesWithoutGravity) {
    auto spec = tank_case(0.04, 0.004);
    spec.gravity = 0.0;
    spec.sound_speed = 10.0;
    WaterSolver<2, double, WendlandC2<2, double>> solver(solver_inputs(spec));
    solver.initialise();
    for (int n = 0; n < 50; ++n) solver.step(1.0);
    double vmax = 0.0;
    for (std::size_t i = 0; i < solver.fluid().size(); ++i)
        vmax = std::max(vmax, std::hypot(solver.fluid().v[0][i], solver.fluid().v[1][i]));
    EXPECT_LT(vmax, 1e-3);
}

TEST(WaterSolver, FloatAndDoubleAgreeOnAShortDamBreak) {
    const CaseSpec spec = small_dam_break(0.0025, 0.05);
    WaterSolver<2, double, WendlandC2<2, double>> d(solver_inputs(spec));
    WaterSolver<2, float, WendlandC2<2, float>> f(solver_inputs(spec));
    d.initialise();
    f.initialise();
    while (d.time() < 0.05) d.step(static_cast<double>(0.05 - d.time()));
    while (f.time() < 0.05 - 1e-7)
        f.step(static_cast<float>(0.05 - f.time()));
    EXPECT_GT(front(d), 0.06); // it moved
    EXPECT_NEAR(front(f), front(d), 0.1 * 0.0025);
}

TEST(WaterSolver, DamBreakIsSecondOrderInTime) {
    // The same dam break at Courant numbers 0.2, 0.1 and 0.05 against 0.025: the positions at t = 0.02 s
    // differ from the finest run's by e(C) ~ C^p. First order (the density rate at the drift's end point, or
    // the viscous terms on v_{n+1/2}; integrator.hpp) gives e(0.2) / e(0.1) = 7/3 and e(0.1) / e(0.05) = 3,
    // second order 63/15 = 4.2 and 5.
    const double end = 0.02;
    auto positions = [&](double cfl) {
        CaseSpec spec = small_dam_break(0.005, end);
        spec.cfl = cfl;
        WaterSolver<2, double, WendlandC2<2, double>> s(solver_inputs(spec));
        s.initialise();
        while (s.time() < end - 1e-12)
            s.step(end - s.time());
        const auto& f = s.fluid();
        std::vector<std::array<double, 2>> x(f.size());
        for (std::size_t i = 0; i < f.size(); ++i)
            x[static_cast<std::size_t>(f.id[i])] = {f.x[0][i], f.x[1][i]};
        return x;
    };
    const auto ref = positions(0.025);
    auto rms = [&](const std::vector<std::array<double, 2>>& x) {
        double sum = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i)
            sum += std::pow(x[i][0] - ref[i][0], 2) + std::pow(x[i][1] - ref[i][1], 2);
        return std::sqrt(sum / static_cast<double>(x.size()));
    };
    const double e1 = rms(positions(0.2)), e2 = rms(positions(0.1)), e3 = rms(positions(0.05));
    EXPECT_GT(e1, 0.0);
    EXPECT_GT(e1 / e2, 3.2) << "e = " << e1 << ", " << e2 << ", " << e3 << " m";
    EXPECT_GT(e2 / e3, 4.0) << "e = " << e1 << ", " << e2 << ", " << e3 << " m";
}

TEST(WaterSolver, StrongDensityDiffusionStaysStable) {
    // delta = 1 (the schema's largest) at the default Courant number: the midpoint density extrapolates the
    // diffusion's rate, stable only below delta dt c0 / h of about 0.16 (time_step.hpp); without
    // density_diffusion_limit this dam break blows up within 0.05 s.
    const CaseSpec spec = small_dam_break(0.005, 0.1, "density_diffusion = 1.0\n");
    WaterSolver<2, double, WendlandC2<2, double>> s(solver_inputs(spec));
    s.initialise();
    while (s.time() < 0.1 - 1e-12)
        s.step(0.1 - s.time());
    EXPECT_EQ(s.find_non_finite(), "");
    double vmax = 0.0;
    for (std::size_t i = 0; i < s.fluid().size(); ++i)
        vmax = std::max(vmax, std::hypot(s.fluid().v[0][i], s.fluid().v[1][i]));
    EXPECT_GT(front(s), 0.1); // it flowed
    EXPECT_LT(vmax, 2.0);  // below 2 sqrt(g H0) = 2 m/s, the shallow-water bound
}
