// The two-fluid solver (two_fluid_solver.hpp) on states with known answers: a column in hydrostatic water
// feels exactly its buoyant weight, the Darcy drag conserves momentum to round-off and relaxes the phases
// without overshoot for any dt, a column behind its closed gate stays at rest, and the submerged case keys.
#include "granval/core/error.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/models/buoyancy.hpp"
#include "granval/sph/solvers/two_fluid_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <omp.h>
#include <optional>
#include <tuple>

using namespace granval;
using namespace granval::sph;

namespace {
const std::string kSubmerged =
    "[tank]\nlength = 0.12\nheight = 0.1\n[water]\nlevel = 0.06\n[soil]\ncolumn_length = "
    "0.032\ncolumn_height = 0.04\n"
    "initial_solid_fraction = 0.6\nyoungs_modulus = 15e6\n[gate]\nremoval = \"kept\"\n"
    "[sph]\ndx = 0.004\nkernel = \"cubic_spline\"\nsmoothing_ratio = 1.2\nwall_layers = 3\ncfl = 0.2\n"
    "artificial_viscosity = 0.1\n[time]\nend = 1.0\n";

CaseSpec submerged_case(const std::vector<std::string>& sets = {}) {
    return resolve_case(config::parse(case_schema(), kSubmerged, "submerged", sets));
}

std::string error_of(const std::vector<std::string>& sets) {
    try {
        submerged_case(sets);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

using Solver = TwoFluidSolver<2, double, CubicSpline<2, double>>;

/// phi_l of every water particle, indexed by id (0..n-1): comparable across cell-list reorderings.
std::vector<double> fluid_fraction_by_id(const Solver& solver) {
    const auto& w = solver.water();
    std::vector<double> phi(w.size());
    for (std::size_t i = 0; i < w.size(); ++i)
        phi[static_cast<std::size_t>(w.id[i])] = solver.fluid_fraction()[i];
    return phi;
}
} // namespace

TEST(LinearFit, ReproducesALinearFieldExactly) {
    LinearFit2<double> fit;
    const double a = 3.0, bx = -2.0, by = 5.0;
    for (int i = -3; i <= 3; ++i)
        for (int j = -1; j <= 3; ++j) { // one-sided in y, like a particle next to a wall
            const double dx = 0.001 * i + 1e-5 * j, dy = 0.001 * j;
            fit.add(1.0 / (1.0 + i * i + j * j), dx, dy, a + bx * dx + by * dy);
        }
    const auto r = fit.solve();
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.value, a, 1e-12);
    EXPECT_NEAR(r.gradient[0], bx, 1e-9);
    EXPECT_NEAR(r.gradient[1], by, 1e-9);
    LinearFit2<double> line; // collinear samples do not determine a gradient
    for (int i = 0; i < 5; ++i)
        line.add(1.0, 0.001 * i, 0.0, 1.0);
    EXPECT_FALSE(line.solve().ok);
}

TEST(TwoFluidSolver, ColumnInHydrostaticWaterFeelsExactlyItsBuoyantWeight) {
    Solver solver(solver_inputs(submerged_case()));
    solver.initialise();
    const double rho_l = 1000.0, g = 9.81, level = 0.06;
    // The exact hydrostatic field on every water particle; the walls extrapolate it (Adami), the soil fits
    // it.
    solver.impose_pressure([&](double, double y) { return rho_l * g * (level - y); });
    const auto& gp = solver.soil_pore_pressure_gradient();
    const auto& p = solver.soil_pore_pressure();
    const auto& s = solver.soil();
    ASSERT_GT(s.size(), 50u);
    // Exact up to the walls' extrapolation, which weighs g.r with each water particle's intrinsic density,
    // rho0 (1 + p / (rho0 c0^2)) = rho0 (1 + 4e-5) at the floor here, instead of the 1000 of the imposed
    // field.
    const double tol = 1e-4 * rho_l * g;
    for (std::size_t k = 0; k < s.size(); ++k) {
        // -grad p / rho~_s = +(rho~_l / rho~_s) g: every particle, in the corner, at the walls, at the top.
        EXPECT_NEAR(gp[0][k], 0.0, tol) << "particle " << s.id[k];
        EXPECT_NEAR(gp[1][k], -rho_l * g, tol) << "particle " << s.id[k];
        EXPECT_NEAR(p[k], rho_l * g * (level - s.x[1][k]), tol * level);
    }
}

TEST(TwoFluidSolver, InFloatTheColumnFeelsItsBuoyantWeightToAFewPartsIn100000) {
    // The float build sums the fit's moments in float lanes (pressure_fit.hpp), the solve is in double: the
    // buoyancy must stay as exact as the walls' extrapolation allows (0.22 Pa/m of 9 810 here, measured).
    TwoFluidSolver<2, float, CubicSpline<2, float>> solver(solver_inputs(submerged_case()));
    solver.initialise();
    const double rho_l = 1000.0, g = 9.81, level = 0.06;
    solver.impose_pressure([&](float, float y) { return static_cast<float>(rho_l * g * (level - y)); });
    const auto& gp = solver.soil_pore_pressure_gradient();
    const auto& s = solver.soil();
    ASSERT_GT(s.size(), 50u);
    double worst = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        worst = std::max(worst, std::abs(static_cast<double>(gp[0][k])));
        worst = std::max(worst, std::abs(static_cast<double>(gp[1][k]) + rho_l * g));
    }
    RecordProperty("worst_gradient_error_Pa_per_m", std::to_string(worst));
    EXPECT_LT(worst, 1e-4 * rho_l * g) << "Pa/m, largest error of grad p over the soil particles";
}

TEST(TwoFluidSolver, InitialWaterIsHydrostaticAndFillsThePores) {
    Solver solver(solver_inputs(submerged_case()));
    solver.initialise();
    const auto& w = solver.water();
    const auto& phi = solver.fluid_fraction();
    double inside = 0.0;
    std::size_t n_in = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
        EXPECT_NEAR(solver.excess_pressure(i), 0.0, 1e-6) << "water particle " << w.id[i];
        if (w.x[0][i] < 0.02 && w.x[1][i] < 0.03) {
            inside += phi[i];
            ++n_in;
        }
    }
    ASSERT_GT(n_in, 10u);
    // To 1e-7, not round-off: wall particles within a support of the column's top (left wall) or of its face
    // (floor) carry the mixture's solid fraction there (mixture_fraction.hpp), a little below the column's
    // 0.6, and the kernel tails of a few of them reach this region (6.5e-9 on the mean).
    EXPECT_NEAR(inside / static_cast<double>(n_in), 0.4, 1e-7) << "phi_l = 1 - phi_s inside the column";
}

TEST(TwoFluidSolver, WaterFractionIsContinuousAsSoilLeavesTheWalls) {
    // The soil particle at the top of the column next to the left wall rises through the water by 2.5
    // supports in steps of dx / 20, entering and leaving the supports of the wall particles above the column
    // where it is the only soil. The walls' solid fraction (mixture_fraction.hpp) must follow it
    // continuously: the Shepard average of the soil jumped from phi_k to 0 there, moving the phi_l of the
    // water beside the wall by 0.07 at one step (a 1e5 Pa shock in the runs).
    Solver solver(solver_inputs(submerged_case()));
    solver.initialise();
    auto& s = solver.soil();
    std::size_t top = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s.x[0][k] < 0.003 && s.x[1][k] > s.x[1][top] - 1e-9) top = k;
    ASSERT_LT(s.x[0][top], 0.003);
    const long id = s.id[top];
    const double dx = 0.004, step = dx / 20.0, support = 2.0 * 1.2 * dx;
    auto by_id = [&solver] { return fluid_fraction_by_id(solver); };
    std::vector<double> before = by_id();
    double worst = 0.0;
    for (double moved = 0.0; moved < 2.5 * support; moved += step) {
        for (std::size_t k = 0; k < s.size(); ++k)
            if (s.id[k] == id) s.x[1][k] += step;
        solver.refresh();
        const std::vector<double> now = by_id();
        for (std::size_t j = 0; j < now.size(); ++j)
            worst = std::max(worst, std::abs(now[j] - before[j]));
        before = now;
    }
    // Moving smoothly, one particle changes a neighbour's phi_l by about 0.013 per dx / 20 here (0.005 per
    // dx / 50: proportional to the step); the Shepard walls jumped by 0.09 whatever the step.
    EXPECT_LT(worst, 0.03) << "largest change of one water particle's phi_l in one step of dx / 20";
}

TEST(TwoFluidSolver, WaterFractionIgnoresWhereTheWaterSitsAmongTheGrains) {
    // Inside the column phi_l is the Shepard average of the soil (mixture_fraction.hpp), so moving pore
    // water among the grains does not change it: one water particle moved by 0.3 dx off its soil partner,
    // then the whole water lattice moved by a quarter of dx. Normalised by the water's kernel sum instead,
    // phi_s would fall by 0.47 phi_s (0.3 / 1.2)^2 = 0.018 for the one particle (its own W(0) stays in the
    // sum, its soil partner leaves); with the shifted lattice it would change by up to 0.044 here. With stiff
    // water that is kPa of pressure from a fraction of dx of seepage.
    Solver solver(solver_inputs(submerged_case()));
    solver.initialise();
    auto& w = solver.water();
    const double dx = 0.004;
    auto by_id = [&solver] { return fluid_fraction_by_id(solver); };
    auto interior = [&w](std::size_t i) { // two supports inside the column, above the floor
        return w.x[0][i] > 0.01 && w.x[0][i] < 0.022 && w.x[1][i] > 0.01 && w.x[1][i] < 0.03;
    };
    const std::vector<double> before = by_id();
    std::size_t moved = w.size();
    for (std::size_t i = 0; i < w.size() && moved == w.size(); ++i)
        if (interior(i)) moved = i;
    ASSERT_LT(moved, w.size());
    const long moved_id = w.id[moved];
    w.x[0][moved] += 0.3 * dx;
    solver.refresh();
    const std::vector<double> one = by_id();
    EXPECT_NEAR(one[static_cast<std::size_t>(moved_id)], before[static_cast<std::size_t>(moved_id)], 1e-5);
    for (std::size_t i = 0; i < w.size(); ++i)
        w.x[1][i] += 0.25 * dx;
    solver.refresh();
    const std::vector<double> shifted = by_id();
    double worst = 0.0;
    std::size_t counted = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
        if (!interior(i)) continue;
        const auto id = static_cast<std::size_t>(w.id[i]);
        worst = std::max(worst, std::abs(shifted[id] - before[id]));
        ++counted;
    }
    EXPECT_GE(counted, 6u);
    EXPECT_LT(worst, 1e-5) << "largest change of an interior phi_l with the water lattice moved by dx / 4";
}

TEST(TwoFluidSolver, DragConservesMomentumAndNeverOvershoots) {
    Solver solver(solver_inputs(submerged_case()));
    solver.initialise();
    auto& s = solver.soil();
    auto& w = solver.water();
    for (std::size_t k = 0; k < s.size(); ++k)
        s.v[0][k] = 0.1;
    auto momentum = [&] {
        double px = 0.0;
        for (std::size_t k = 0; k < s.size(); ++k)
            px += s.m[k] * s.v[0][k];
        for (std::size_t i = 0; i < w.size(); ++i)
            px += w.m[i] * w.v[0][i];
        return px;
    };
    const double p0 = momentum();
    solver.drag_step(1e-5); // dt << tau: the explicit drag C_d (v_l - v_s)
    EXPECT_NEAR(momentum(), p0, 1e-13 * std::abs(p0));
    solver.drag_step(10.0); // dt >> tau (k = 5e-4: tau ~ 1e-4 s): relaxed, stable, still conserving
    EXPECT_NEAR(momentum(), p0, 1e-13 * std::abs(p0));
    double smin = 1.0, smax = -1.0, wmin = 1.0, wmax = -1.0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        smin = std::min(smin, s.v[0][k]);
        smax = std::max(smax, s.v[0][k]);
    }
    for (std::size_t i = 0; i < w.size(); ++i) {
        wmin = std::min(wmin, w.v[0][i]);
        wmax = std::max(wmax, w.v[0][i]);
    }
    // No velocity leaves the interval spanned before the step: the exchange is a convex averaging.
    EXPECT_GE(smin, -1e-12);
    EXPECT_LE(smax, 0.1 + 1e-12);
    EXPECT_GE(wmin, -1e-12);
    EXPECT_LE(wmax, 0.1 + 1e-12);
    EXPECT_LT(smax - smin, 0.1) << "the soil's velocities were drawn towards the water's";
}

TEST(TwoFluidSolver, DragPorosityOfTheWaterDragsHarderAtTheColumnsSurfaceOnly) {
    // fluid.drag_porosity = water takes phi_l of the water particle (the authors' code), grains that of the
    // soil particle. Inside the column the two agree; at its surface the water's phi_l tends to 1, above the
    // pack's porosity, so the soil there receives more momentum from the same relative motion.
    auto gained = [](const std::string& porosity) {
        Solver solver(solver_inputs(submerged_case({"fluid.drag_porosity=" + porosity})));
        solver.initialise();
        auto& s = solver.soil();
        for (std::size_t k = 0; k < s.size(); ++k)
            s.v[0][k] = 0.1;
        solver.drag_step(1e-6); // dt << tau: the explicit drag, linear in C_d
        std::vector<double> lost(s.size());
        for (std::size_t k = 0; k < s.size(); ++k)
            lost[static_cast<std::size_t>(s.id[k])] = s.m[k] * (0.1 - s.v[0][k]);
        return lost;
    };
    const std::vector<double> grains = gained("grains"), water = gained("water");
    ASSERT_EQ(grains.size(), water.size());
    double total_grains = 0.0, total_water = 0.0, largest_ratio = 0.0, smallest_ratio = 1e9;
    for (std::size_t k = 0; k < grains.size(); ++k) {
        ASSERT_GT(grains[k], 0.0);
        total_grains += grains[k];
        total_water += water[k];
        largest_ratio = std::max(largest_ratio, water[k] / grains[k]);
        smallest_ratio = std::min(smallest_ratio, water[k] / grains[k]);
    }
    EXPECT_GT(total_water, 1.02 * total_grains) << "the surface grains see clear water's phi_l";
    EXPECT_GT(largest_ratio, 1.5) << "at the surface phi_l -> 1 against the pack's porosity";
    EXPECT_GT(smallest_ratio, 0.8) << "inside the column the two porosities agree";
}

TEST(TwoFluidSolver, ColumnBehindClosedGateStaysAtRestInWater) {
    Solver solver(solver_inputs(submerged_case()));
    solver.initialise();
    solver.release(); // removal = "kept": the gate stays
    while (solver.time() < 0.05)
        solver.step(0.05 - solver.time());
    double vmax = 0.0;
    const auto& s = solver.soil();
    for (std::size_t k = 0; k < s.size(); ++k)
        vmax = std::max(vmax, std::hypot(s.v[0][k], s.v[1][k]));
    EXPECT_LT(vmax, 1e-3) << "m/s";
    const PorePressureSummary pp = solver.pore_pressure_summary();
    EXPECT_GT(pp.particles, 10u);
    EXPECT_LT(std::abs(pp.excess_mean), 0.05 * 1000.0 * 9.81 * 0.04)
        << "Pa, against the hydrostatic 392 Pa at the base";
}

TEST(TwoFluidSolver, StiffSoilSubStepsInsideTheWatersStep) {
    // Table I's E = 150 MPa: the soil's elastic limit (P-wave speed 383 m/s) is about a quarter of the pore
    // water's (c0 = 94 m/s here), so the soil takes sub-steps and the water its own, longer step.
    const std::vector<std::string> stiff{"soil.youngs_modulus=150e6"};
    auto sets = [&](std::vector<std::string> more) {
        more.insert(more.begin(), stiff.begin(), stiff.end());
        return submerged_case(more);
    };
    Solver lock(solver_inputs(sets({"sph.soil_substeps=1"})));
    lock.initialise();
    const double soil_dt = lock.soil_solver().stable_dt(), water_dt = lock.water_stable_dt();
    ASSERT_LT(3.0 * soil_dt, water_dt) << "the case must make the soil the stiffer phase";
    EXPECT_DOUBLE_EQ(lock.step(1.0), soil_dt) << "lockstep: both at the smaller limit";
    EXPECT_EQ(lock.last_substeps(), 1);

    Solver sub(solver_inputs(sets({})));
    sub.initialise();
    const double dt = sub.step(1.0);
    const int n = sub.last_substeps();
    EXPECT_GE(n, 3);
    EXPECT_LE(dt, water_dt) << "the water's own limit";
    EXPECT_LE(dt / n, soil_dt * (1 + 1e-12)) << "every sub-step within the soil's limit";
    EXPECT_GT(dt / (n - 1), soil_dt) << "no more sub-steps than needed, or one more for the full water step";
    EXPECT_DOUBLE_EQ(sub.soil_solver().time(), sub.time());

    Solver capped(solver_inputs(sets({"sph.soil_substeps=2"})));
    capped.initialise();
    EXPECT_DOUBLE_EQ(capped.step(1.0), 2.0 * soil_dt);
    EXPECT_EQ(capped.last_substeps(), 2);

    // Glycerine-like k = 5e-5 m/s: the drag's relaxation time tau = 1 / (C_d (1/rho_s + 1/rho_l)) with
    // Eq. (14)'s C_d = phi_l^2 rho~_l g / k at phi_s = 0.6 is 10 us, so the sub-stepped water step is held
    // to tau / 2 (the split drag then misses the drainage velocity by at most 2 %).
    Solver slow(solver_inputs(sets({"fluid.hydraulic_conductivity=5e-5"})));
    slow.initialise();
    const double tau = drag_relaxation_time(0.6 * 2500.0, 0.4 * 1000.0, 0.4 * 0.4 * 1000.0 * 9.81 / 5e-5);
    ASSERT_LT(0.5 * tau, water_dt);
    ASSERT_GT(0.5 * tau, soil_dt);
    EXPECT_LE(slow.step(1.0), 0.5 * tau * (1 + 1e-12));
    EXPECT_GE(slow.last_dt(), std::floor(0.5 * tau / soil_dt) * soil_dt * (1 - 1e-12))
        << "s: the cap itself, or the longest whole number of the soil's steps within it";

    EXPECT_NE(error_of({"sph.soil_substeps=-1"}).find("sph.soil_substeps"), std::string::npos);
}

TEST(TwoFluidSolver, SubSteppedSoilAddsNoErrorToTheWatersStep) {
    // The same collapse (gate removed at t = 0, loose, critical-state dilatancy) to 0.07 s, twice with the
    // same water step of about 8 us: (a) in lockstep, the soil at its own limit of 7.9 us (E = 15 MPa, CFL
    // 0.2), (b) sub-stepped, the soil in 4 sub-steps of 2 us (CFL 0.05) inside each water step of 8 us, so
    // the soil's step is 4x shorter. The soft pore water (c0 = 30 m/s) makes (b)'s water step as long as
    // (a)'s. The sub-steps must not move the grains otherwise than (a) does: measured, no grain differs by
    // more than 2 um, 0.1 % of the largest displacement (1.8 mm), and the means by 0.02-0.03 % (at 0.1 s;
    // the test allows 1 % and 0.3 %). What the grains' displacements do depend on
    // is the water's step itself, to first order (docs/models.md "Soil sub-steps": at 0.1 s the mean one
    // grows by 1.2 % from a lockstep of 2 us to one of 8 us, and by 4.5 % more with 4 sub-steps in 32 us).
    const std::vector<std::string> common{"fluid.sound_speed=30", "gate.removal=\"instant\"",
                                          "soil.dilatancy_model=\"critical_state\"",
                                          "soil.initial_solid_fraction=0.55"};
    // One thread: the small sets' pair loops would run in parallel (above kParallelPairThreshold) and, beside
    // other tests on a 2-core machine, spend the run in their barriers (335 s instead of 20 s in CI).
    struct OneThread {
        int before = omp_get_max_threads();
        OneThread() { omp_set_num_threads(1); }
        ~OneThread() { omp_set_num_threads(before); }
    };
    std::optional<OneThread> one_thread(std::in_place);
    constexpr double kEnd = 0.07;
    auto run = [&](const std::vector<std::string>& more) {
        std::vector<std::string> sets = common;
        sets.insert(sets.end(), more.begin(), more.end());
        auto solver = std::make_unique<Solver>(solver_inputs(submerged_case(sets)));
        solver->initialise();
        solver->release();
        solver->step(1.0);
        const int n = solver->last_substeps();
        const double dt = solver->last_dt();
        while (solver->time() < kEnd - 1e-12)
            solver->step(kEnd - solver->time());
        return std::tuple{std::move(solver), n, dt};
    };
    const auto [lock, n_lock, dt_lock] = run({"sph.soil_substeps=1"});
    const auto [sub, n_sub, dt_sub] = run({"sph.cfl=0.05"});
    one_thread.reset();
    EXPECT_EQ(n_lock, 1);
    EXPECT_EQ(n_sub, 4);
    EXPECT_NEAR(dt_sub, dt_lock, 0.05 * dt_lock) << "s: the same water step";
    auto positions_by_id = [](const Solver& s) {
        const auto& soil = s.soil();
        std::vector<std::array<double, 2>> x(soil.size());
        for (std::size_t k = 0; k < soil.size(); ++k)
            x[static_cast<std::size_t>(soil.id[k])] = {soil.x[0][k], soil.x[1][k]};
        return x;
    };
    Solver start(solver_inputs(submerged_case(common)));
    start.initialise();
    const auto x0 = positions_by_id(start), xl = positions_by_id(*lock), xs = positions_by_id(*sub);
    double largest = 0.0, worst = 0.0;
    std::array<double, 2> mean_l{0, 0}, mean_s{0, 0};
    for (std::size_t k = 0; k < x0.size(); ++k) {
        largest = std::max(largest, std::hypot(xl[k][0] - x0[k][0], xl[k][1] - x0[k][1]));
        worst = std::max(worst, std::hypot(xl[k][0] - xs[k][0], xl[k][1] - xs[k][1]));
        for (int d = 0; d < 2; ++d) {
            mean_l[d] += (xl[k][d] - x0[k][d]) / static_cast<double>(x0.size());
            mean_s[d] += (xs[k][d] - x0[k][d]) / static_cast<double>(x0.size());
        }
    }
    RecordProperty("largest_displacement_m", std::to_string(largest));
    RecordProperty("largest_difference_m", std::to_string(worst));
    EXPECT_GT(largest, 1.5e-3) << "m: the column must have moved";
    EXPECT_LT(worst, 0.01 * largest) << "m, against the largest displacement " << largest << " m";
    for (int d = 0; d < 2; ++d) {
        EXPECT_GT(std::abs(mean_l[d]), 5e-4) << "m, mean displacement along " << d;
        EXPECT_NEAR(mean_s[d], mean_l[d], 0.003 * std::abs(mean_l[d])) << "m, mean displacement along " << d;
    }
    const PorePressureSummary pl = lock->pore_pressure_summary(), ps = sub->pore_pressure_summary();
    EXPECT_GT(pl.excess_mean, 20.0) << "Pa: the loose column compacts";
    EXPECT_NEAR(ps.excess_mean, pl.excess_mean, 0.01 * pl.excess_mean) << "Pa";
}

TEST(TwoFluidSolver, ARateDependentSkeletonInAViscousFluidCollapsesMoreSlowly) {
    // The loose column of kSubmerged released in the glycerine solution's viscosity (1.2e-2 Pa s), with and
    // without soil.rate_dependence = viscous_number: the rate terms of mu(I_v) only add friction and lower
    // phi_eq, so after 0.06 s the grains have moved less on average. The column's front moves about 1.5 cm in
    // that time, the mean grain about 0.9 mm.
    struct OneThread {
        int before = omp_get_max_threads();
        OneThread() { omp_set_num_threads(1); }
        ~OneThread() { omp_set_num_threads(before); }
    } one_thread;
    auto mean_displacement = [](const std::vector<std::string>& more) {
        std::vector<std::string> sets{"fluid.dynamic_viscosity=1.2e-2", "fluid.sound_speed=30",
                                      "gate.removal=\"instant\"", "soil.dilatancy_model=\"critical_state\"",
                                      "soil.initial_solid_fraction=0.55"};
        sets.insert(sets.end(), more.begin(), more.end());
        Solver solver(solver_inputs(submerged_case(sets)));
        solver.initialise();
        std::vector<double> x0(solver.soil().size()), y0(x0.size());
        for (std::size_t i = 0; i < x0.size(); ++i) {
            x0[static_cast<std::size_t>(solver.soil().id[i])] = solver.soil().x[0][i];
            y0[static_cast<std::size_t>(solver.soil().id[i])] = solver.soil().x[1][i];
        }
        solver.release();
        while (solver.time() < 0.06 - 1e-12)
            solver.step(0.06 - solver.time());
        double sum = 0.0;
        for (std::size_t i = 0; i < x0.size(); ++i) {
            const auto k = static_cast<std::size_t>(solver.soil().id[i]);
            sum += std::hypot(solver.soil().x[0][i] - x0[k], solver.soil().x[1][i] - y0[k]);
        }
        return sum / static_cast<double>(x0.size());
    };
    const double plain = mean_displacement({});
    const double rate = mean_displacement({"soil.rate_dependence=viscous_number"});
    EXPECT_GT(plain, 5e-4) << "the column collapses";
    EXPECT_LT(rate, plain) << "mean displacement with the rate terms " << rate << " m, without " << plain << " m";
}

TEST(TwoFluidSolver, WallRepulsionActsOnlyOnPoreWaterSinkingIntoTheFloor) {
    // At rest the walls' repulsion (models/wall_repulsion.hpp) must not touch a single acceleration; a water
    // particle of the column's bottom row moved down to 0.1 dx above the floor must feel Monaghan's force
    // from the wall particles within r0 = 0.8 dx, on top of what the Adami walls give it.
    Solver on(solver_inputs(submerged_case())), off(solver_inputs(submerged_case({"sph.wall_repulsion=0"})));
    on.initialise();
    off.initialise();
    const auto& w_on = on.water();
    const auto& w_off = off.water();
    ASSERT_EQ(w_on.size(), w_off.size());
    for (std::size_t i = 0; i < w_on.size(); ++i) {
        ASSERT_EQ(w_on.a[0][i], w_off.a[0][i]) << "water particle " << i;
        ASSERT_EQ(w_on.a[1][i], w_off.a[1][i]) << "water particle " << i;
    }
    const double dx = 0.004, h = 1.2 * dx;
    std::size_t low = w_on.size();
    for (std::size_t i = 0; i < w_on.size(); ++i) // bottom row, under the column, away from the left wall
        if (std::abs(w_on.x[1][i] - 0.5 * dx) < 1e-9 && std::abs(w_on.x[0][i] - 0.014) < 0.5 * dx) low = i;
    ASSERT_LT(low, w_on.size());
    for (Solver* s : {&on, &off}) {
        s->water().x[1][low] = 0.1 * dx;
        s->refresh();
    }
    // Monaghan's sum over the wall particles of the solver, with the loop's regularised 1 / (r^2 + eta^2).
    const auto rep = WallRepulsion<double>::monaghan(5.0, 9.81, 0.06, dx);
    const auto& walls = on.water_wall();
    double ax = 0, ay = 0;
    int within = 0;
    for (std::size_t k = 0; k < walls.size(); ++k) {
        const double rx = w_on.x[0][low] - walls.x[0][k], ry = w_on.x[1][low] - walls.x[1][k];
        const double f = rep.factor(1.0 / (rx * rx + ry * ry + 0.01 * h * h));
        within += f > 0;
        ax += f * rx;
        ay += f * ry;
    }
    EXPECT_EQ(within, 1) << "only the wall particle right below, at 0.6 dx";
    EXPECT_GT(ay, 1e3 * 9.81) << "m/s^2";
    EXPECT_NEAR(w_on.a[1][low] - w_off.a[1][low], ay, 1e-9 * ay);
    EXPECT_NEAR(w_on.a[0][low] - w_off.a[0][low], ax, 1e-9 * ay);
}

TEST(TwoFluidCase, SubmergedKeysAndErrors) {
    const CaseSpec c = submerged_case();
    EXPECT_TRUE(c.submerged());
    EXPECT_DOUBLE_EQ(c.pore.hydraulic_conductivity, 5e-4);
    // The pore water's automatic c0 = 100 sqrt(g' H0), g' = g (rho~_s/rho~_l - 1) phi_s / phi_l: 119.95 m/s
    // for Table I's loose column of 8 cm, 132.88 m/s dense; the skeleton's stiffness does not enter it.
    const double g_reduced =
        9.81 * (c.soil.density / c.density - 1.0) * c.soil.solid_fraction / (1.0 - c.soil.solid_fraction);
    EXPECT_NEAR(c.sound_speed, 100.0 * std::sqrt(g_reduced * c.soil.column_height), 1e-9);
    EXPECT_NEAR(pore_sound_speed(9.81, 2.5, 0.55, 0.08), 119.95, 0.01);
    EXPECT_NEAR(pore_sound_speed(9.81, 2.5, 0.60, 0.08), 132.88, 0.01);
    EXPECT_DOUBLE_EQ(submerged_case({"soil.youngs_modulus=15e6"}).sound_speed,
                     submerged_case({"soil.youngs_modulus=150e6"}).sound_speed);
    EXPECT_DOUBLE_EQ(submerged_case({"fluid.sound_speed=60"}).sound_speed, 60.0) << "given, taken as it is";
    const CaseSpec kc =
        submerged_case({"fluid.hydraulic_conductivity=0", "soil.initial_solid_fraction=0.55"});
    EXPECT_TRUE(kc.pore.kozeny_carman);
    EXPECT_NEAR(kc.pore.hydraulic_conductivity, 1.77e-3, 0.01e-3) << "Eq. (15) with Table I values";
    EXPECT_DOUBLE_EQ(c.wall_repulsion, 5.0) << "Monaghan's D = 5 g H by default";
    EXPECT_NE(error_of({"sph.wall_repulsion=-1"}).find("sph.wall_repulsion"), std::string::npos);
    EXPECT_NE(error_of({"water.level=0.03"}).find("water.level"), std::string::npos);
    EXPECT_NE(error_of({"fluid.hydraulic_conductivity=-1"}).find("fluid.hydraulic_conductivity"),
              std::string::npos);
    EXPECT_NE(error_of({"soil.initial_solid_fraction=1.2"}).find("soil.initial_solid_fraction"),
              std::string::npos);
    EXPECT_NE(error_of({"soil.equilibrium_solid_fraction=0"}).find("soil.equilibrium_solid_fraction"),
              std::string::npos);
    EXPECT_NE(error_of({"water.column_length=0.05", "water.column_height=0.08"}).find("water.column_length"),
              std::string::npos);
}
