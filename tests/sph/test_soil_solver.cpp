// The assembled dry-soil solver (soil_solver.hpp) on small states with known answers, and the soil case keys.
#include "granval/core/error.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/solvers/soil_solver.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <utility>

using namespace granval;
using namespace granval::sph;

namespace {
const std::string kColumn =
    "[tank]\nlength = 0.2\nheight = 0.1\n[soil]\ncolumn_length = 0.03\ncolumn_height = 0.04\n"
    "[sph]\ndx = 0.004\nkernel = \"cubic_spline\"\nsmoothing_ratio = 1.2\nwall_layers = 3\n"
    "cfl = 0.2\n[time]\nend = 1.0\n";

CaseSpec soil_case(const std::vector<std::string>& sets = {}) {
    return resolve_case(config::parse(case_schema(), kColumn, "soil", sets));
}

std::string error_of(const std::vector<std::string>& sets) {
    try {
        soil_case(sets);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

using Solver = SoilSolver<2, double, CubicSpline<2, double>>;

/// The soft column (E = 1 MPa) released at t = 0 and run to t_end: the farthest and the highest soil
/// particle.
std::pair<double, double> extent_after(double t_end, const std::vector<std::string>& sets) {
    std::vector<std::string> all{"soil.youngs_modulus=1e6"};
    all.insert(all.end(), sets.begin(), sets.end());
    Solver solver(solver_inputs(soil_case(all)));
    solver.initialise();
    solver.release();
    while (solver.time() < t_end)
        solver.step(t_end - solver.time());
    double xmax = 0.0, ymax = 0.0;
    for (std::size_t i = 0; i < solver.soil().size(); ++i) {
        xmax = std::max(xmax, solver.soil().x[0][i]);
        ymax = std::max(ymax, solver.soil().x[1][i]);
    }
    return {xmax, ymax};
}
} // namespace

TEST(SoilSolver, GeostaticColumnBehindClosedGateStaysAtRest) {
    // E lowered (morphology is insensitive to it, Wang et al. 2017 Sec. IV) so 0.05 s takes few steps.
    Solver solver(solver_inputs(soil_case({"soil.youngs_modulus=1e6"})));
    solver.initialise();
    ASSERT_TRUE(solver.gate_in_place());
    while (solver.time() < 0.05)
        solver.step(0.05 - solver.time());
    const auto& s = solver.soil();
    // The weight is carried: the mean sigma_yy below the top support matches the mean geostatic stress there
    // (single particles show the row-to-row oscillation of SPH stress, +-50 %, that the mean does not).
    double vmax = 0.0, sum = 0.0, sum_geo = 0.0;
    const double gamma = 2500.0 * 0.6 * 9.81, H = 0.04;
    for (std::size_t i = 0; i < s.size(); ++i) {
        vmax = std::max(vmax, std::hypot(s.v[0][i], s.v[1][i]));
        const double depth = H - s.x[1][i];
        if (depth < 0.01) continue; // the top rows, within a support of the free surface
        sum += solver.state().stress[i].yy;
        sum_geo += -gamma * depth;
    }
    EXPECT_LT(vmax, 0.01) << "m/s; free fall over 0.05 s would reach 0.49 m/s";
    EXPECT_NEAR(sum / sum_geo, 1.0, 0.15) << "mean sigma_yy over the mean geostatic gamma depth";
}

TEST(SoilSolver, ReleasedColumnFlowsOutAndKeepsItsMass) {
    Solver solver(solver_inputs(soil_case({"soil.youngs_modulus=1e6"})));
    solver.initialise();
    solver.release();
    EXPECT_FALSE(solver.gate_in_place());
    double m0 = 0.0;
    for (double m : solver.soil().m)
        m0 += m;
    while (solver.time() < 0.1)
        solver.step(0.1 - solver.time());
    double xmax = 0.0, m1 = 0.0;
    for (std::size_t i = 0; i < solver.soil().size(); ++i) {
        xmax = std::max(xmax, solver.soil().x[0][i]);
        m1 += solver.soil().m[i];
    }
    EXPECT_GT(xmax, 0.03 + 0.004) << "the face moved out";
    EXPECT_DOUBLE_EQ(m0, m1);
    EXPECT_TRUE(solver.find_non_finite().empty());
}

TEST(SoilSolver, FreePairConservesMomentum) {
    // Two soil particles far from every wall, different stresses and an approaching velocity, no gravity:
    // the pair forces (stress, artificial viscosity, artificial stress) must be equal and opposite.
    auto spec = soil_case({"gravity.g=0"});
    Solver solver(solver_inputs(spec));
    solver.initialise();
    auto& s = solver.soil();
    auto& st = solver.state();
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n;
         ++i) { // park all particles far apart in the middle of the tank, out of range
        s.x[0][i] = 0.015 + 0.0105 * static_cast<double>(i % 17); // 0.0105 m > the support 2.4 dx = 0.0096 m
        s.x[1][i] = 0.12 + 0.0105 * static_cast<double>(i / 17);
        s.v[0][i] = s.v[1][i] = 0.0;
        st.stress[i] = {};
    }
    s.x[0][0] = 0.1, s.x[1][0] = 0.2;
    s.x[0][1] = 0.1 + 0.004, s.x[1][1] = 0.2 + 0.001;
    s.v[0][0] = 0.3, s.v[0][1] = -0.2, s.v[1][1] = 0.1;
    st.stress[0] = {-1000.0, -2000.0, -900.0, 300.0};
    st.stress[1] = {500.0, -100.0, 0.0, -200.0}; // tensile: artificial stress active
    const std::int64_t a = s.id[0], b = s.id[1];
    solver.refresh();
    double px = 0.0, py = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < solver.soil().size(); ++i) {
        if (solver.soil().id[i] != a && solver.soil().id[i] != b) continue;
        px += solver.soil().m[i] * solver.soil().a[0][i];
        py += solver.soil().m[i] * solver.soil().a[1][i];
        scale += solver.soil().m[i] * std::hypot(solver.soil().a[0][i], solver.soil().a[1][i]);
    }
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(std::hypot(px, py), 1e-12 * scale);
}

TEST(SoilSolver, ArtificialStressVanishesForCompressiveStates) {
    using T = SymTensor<2, double>;
    for (const T& s : {T{-1.0, -2.0, -1.0, 0.5}, T{-10.0, -10.0, -10.0, 0.0}, T{0.0, -3.0, -1.0, 0.0}}) {
        const T r = artificial_stress(s, 1500.0, 0.3);
        EXPECT_EQ(r, T{}) << s.xx << " " << s.yy << " " << s.xy;
    }
    const T r = artificial_stress(T{100.0, -50.0, 0.0, 0.0}, 10.0, 0.3);
    EXPECT_NEAR(r.xx, -0.3 * 100.0 / 100.0, 1e-12);
    EXPECT_NEAR(r.yy, 0.0, 1e-12);
    // Rotation: a tensile principal stress at 45 deg gives R along the same axis.
    const T q = artificial_stress(T{50.0, 50.0, 0.0, 50.0}, 1.0, 1.0);
    EXPECT_NEAR(q.xx, -50.0, 1e-9);
    EXPECT_NEAR(q.xy, -50.0, 1e-9);
}

TEST(SoilCase, BadInputNamesTheKey) {
    EXPECT_NE(error_of({"soil.friction_angle=0"}).find("soil.friction_angle"), std::string::npos);
    EXPECT_NE(error_of({"soil.friction_angle=90"}).find("soil.friction_angle"), std::string::npos);
    EXPECT_NE(error_of({"soil.poisson_ratio=0.5"}).find("soil.poisson_ratio"), std::string::npos);
    EXPECT_NE(error_of({"soil.poisson_ratio=0"}).find("soil.poisson_ratio"), std::string::npos);
    EXPECT_NE(error_of({"soil.youngs_modulus=0"}).find("soil.youngs_modulus"), std::string::npos);
    EXPECT_NE(error_of({"soil.youngs_modulus=-1"}).find("soil.youngs_modulus"), std::string::npos);
    EXPECT_NE(error_of({"soil.column_length=0.3"}).find("soil.column_length"), std::string::npos);
    EXPECT_NE(error_of({"soil.column_x0=0.18"}).find("does not fit the tank"), std::string::npos);
    EXPECT_NE(error_of({"soil.column_height=0.2"}).find("soil.column_height"), std::string::npos);
    EXPECT_NE(error_of({"soil.dilatancy_angle=30"}).find("soil.dilatancy_angle"), std::string::npos);
    EXPECT_NE(error_of({"water.level=0.01"}).find("below the soil column top"), std::string::npos);
    const std::string walls = error_of({"soil.side_wall_friction=20"});
    EXPECT_NE(walls.find("soil.side_wall_friction"), std::string::npos) << walls;
    EXPECT_NE(walls.find("tank.width"), std::string::npos) << walls;
    EXPECT_NE(error_of({"soil.side_wall_friction=-1"}).find("soil.side_wall_friction"), std::string::npos);
    EXPECT_NE(error_of({"tank.width=-0.1"}).find("tank.width"), std::string::npos);
    EXPECT_EQ(error_of({"soil.side_wall_friction=20", "tank.width=0.1"}), "");
    EXPECT_EQ(error_of({}), "");
}

TEST(SoilSolver, LiftedGateRisesAndLeaves) {
    Solver solver(
        solver_inputs(soil_case({"soil.youngs_modulus=1e6", "gate.removal=lifted", "gate.lift_speed=1.0"})));
    solver.initialise();
    solver.release();
    while (solver.time() < 0.02)
        solver.step(0.02 - solver.time());
    EXPECT_TRUE(solver.gate_in_place()) << "at 1 m/s the gate's foot is at 0.02 m, below the column top";
    while (solver.time() < 0.08)
        solver.step(0.08 - solver.time());
    EXPECT_FALSE(solver.gate_in_place()) << "removed once its foot is a support above the column top";
    EXPECT_TRUE(solver.find_non_finite().empty());
}

TEST(SoilSolver, AFreeSlipLiftedGateLeavesTheColumnTopWhereItWas) {
    // A no-slip gate lifted at 0.8 m/s shears the soil beside it at 0.8 m/s per particle spacing and drags
    // the column up (dry_loose at dx = 5 mm: the top 24 mm higher at 0.08 s, docs/models.md; this smaller
    // column at dx = 4 mm is asked for more than dx by 0.04 s); a smooth gate slides past it.
    auto top_rise = [](const std::string& gate_condition) {
        Solver solver(
            solver_inputs(soil_case({"soil.youngs_modulus=150e6", "gate.removal=lifted",
                                     "gate.lift_speed=0.8", "gate.wall_condition=" + gate_condition})));
        solver.initialise();
        const auto top = [&] {
            return *std::max_element(solver.soil().x[1].begin(), solver.soil().x[1].end());
        };
        const double before = top();
        solver.release();
        while (solver.time() < 0.04)
            solver.step(0.04 - solver.time());
        return top() - before;
    };
    const double dx = 0.004, smooth = top_rise("free_slip"), rough = top_rise("no_slip");
    EXPECT_LT(smooth, 0.1 * dx) << "a free-slip gate lifted the column top";
    EXPECT_GT(rough, smooth + dx) << "gate.wall_condition = no_slip had no effect";
}

TEST(SoilSolver, FreeSlipFloorLetsTheColumnSpreadFartherThanNoSlip) {
    auto front_after = [](const std::vector<std::string>& sets) { return extent_after(0.1, sets).first; };
    const double no_slip = front_after({}), free_slip = front_after({"soil.wall_condition=free_slip"});
    const double basal = front_after({"soil.basal_friction=20"});
    EXPECT_GT(free_slip, no_slip);
    EXPECT_GE(basal, no_slip - 0.004);
    EXPECT_LE(basal, free_slip + 0.004);
}

TEST(SoilSolver, TheRateDependenceLeavesADryColumnAsItIs) {
    // A dry skeleton has no pore fluid: I_v = 0, so soil.rate_dependence = viscous_number is the paper's
    // model.
    const auto plain = extent_after(0.05, {"soil.dilatancy_model=critical_state"});
    const auto rate =
        extent_after(0.05, {"soil.dilatancy_model=critical_state", "soil.rate_dependence=viscous_number",
                            "fluid.dynamic_viscosity=1.2e-2"});
    EXPECT_EQ(plain, rate);
}

TEST(SoilSolver, SideWallFrictionShortensTheDeposit) {
    // Side walls 5 cm apart with delta_w = 20 deg: the 3 x 4 cm column stops shorter and higher (granval
    // simulate's front 76.0 against 84.1 mm, top 28.4 against 27.0 mm at 0.3 s, when both have stopped);
    // without the term the two runs are identical and this fails.
    const double dx = 0.004;
    const auto [plane_x, plane_y] = extent_after(0.3, {"tank.width=0.05"});
    const auto [walls_x, walls_y] = extent_after(0.3, {"tank.width=0.05", "soil.side_wall_friction=20"});
    EXPECT_LT(walls_x, plane_x - dx) << "plane strain " << plane_x << " m, with side walls " << walls_x
                                     << " m";
    EXPECT_GT(walls_y, plane_y + 0.1 * dx) << "plane strain " << plane_y << " m, with side walls " << walls_y;
    EXPECT_GT(walls_x, 0.03 + 5 * dx) << "the column still collapses";
}

TEST(SoilSolver, RelaxationBehindTheGateEndsAtRestAtTimeZero) {
    Solver solver(solver_inputs(soil_case({"soil.youngs_modulus=1e6"})));
    solver.initialise();
    solver.relax(0.02);
    EXPECT_EQ(solver.time(), 0.0);
    EXPECT_TRUE(solver.gate_in_place());
    for (std::size_t i = 0; i < solver.soil().size(); ++i) {
        EXPECT_EQ(solver.soil().v[0][i], 0.0);
        EXPECT_EQ(solver.state().plastic_strain[i], 0.0);
    }
}

TEST(SoilSolver, NonFiniteStressIsReportedWithParticleAndPlace) {
    Solver solver(solver_inputs(soil_case({"soil.youngs_modulus=1e6"})));
    solver.initialise();
    EXPECT_TRUE(solver.find_non_finite().empty());
    solver.state().stress[3].xy = std::nan("");
    const std::string msg = solver.find_non_finite();
    EXPECT_NE(msg.find("stress of soil particle " + std::to_string(solver.soil().id[3])), std::string::npos)
        << msg;
    EXPECT_NE(msg.find(" m"), std::string::npos) << msg;
}

TEST(SoilSolver, CriticalStateSolidFractionRelaxesTowardsEquilibrium) {
    Solver solver(solver_inputs(
        soil_case({"soil.youngs_modulus=1e6", "soil.dilatancy_model=critical_state",
                   "soil.initial_solid_fraction=0.60", "soil.equilibrium_solid_fraction=0.58"})));
    solver.initialise();
    solver.release();
    while (solver.time() < 0.05)
        solver.step(0.05 - solver.time());
    double lo = 1.0, hi = 0.0;
    for (double phi : solver.state().solid_fraction)
        lo = std::min(lo, phi), hi = std::max(hi, phi);
    EXPECT_GE(lo, 0.58) << "never passes phi_eq";
    EXPECT_LE(hi, 0.60);
    EXPECT_LT(lo, 0.60 - 1e-4) << "sheared particles dilated";
}

namespace {
/// A row of soil grains on the floor, `spacing` apart, sliding at v0 + stretch (x - x_first) with zero
/// stress; returns each grain's (distance slid, final speed) after `duration`, by id.
std::vector<std::pair<double, double>> slide(const std::vector<std::string>& sets, double spacing, double v0,
                                             double stretch, double duration) {
    std::vector<std::string> all{"soil.youngs_modulus=1e6", "soil.column_length=0.032",
                                 "soil.column_height=0.004", "gate.present=false"};
    all.insert(all.end(), sets.begin(), sets.end());
    Solver solver(solver_inputs(soil_case(all)));
    solver.initialise();
    auto& s = solver.soil();
    std::vector<double> x0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        s.x[0][i] = 0.05 + spacing * static_cast<double>(i);
        s.v[0][i] = v0 + stretch * spacing * static_cast<double>(i);
        x0.push_back(s.x[0][i]);
        solver.state().stress[i] = {};
    }
    solver.refresh();
    while (solver.time() < duration)
        solver.step(duration - solver.time());
    std::vector<std::pair<double, double>> out(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto k = static_cast<std::size_t>(s.id[i]);
        out[k] = {s.x[0][i] - x0[k], std::hypot(s.v[0][i], s.v[1][i])};
    }
    return out;
}
} // namespace

TEST(SoilSolver, GrainsSlidingOnAFrictionalFloorStopAfterTheirCoulombDistance) {
    // Stress-free grains sliding at v0 on a floor of friction angle phi_b stop after v0^2 / (2 tan(phi_b) g);
    // before the Coulomb floor friction the basal option let them slide 2.4-3.4x as far (some still moving).
    const double v0 = 0.3, g = 9.81;
    const double coulomb = v0 * v0 / (2.0 * std::tan(10.0 * std::numbers::pi / 180.0) * g); // 26.0 mm
    for (const auto& [d, v] : slide({"soil.basal_friction=10"}, 0.012, v0, 0.0, 0.3)) {
        EXPECT_NEAR(d, coulomb, 0.05 * coulomb);
        EXPECT_LT(v, 1e-3);
    }
    double farthest = 0.0;
    for (const auto& [d, v] :
         slide({"soil.basal_friction=10", "soil.floor_friction=false"}, 0.012, v0, 0.0, 0.3))
        farthest = std::max(farthest, d);
    EXPECT_GT(farthest, 2.0 * coulomb) << "the capped wall shear stress alone resists much less";
}

TEST(SoilSolver, NoSlipFloorStopsGrainsWithinTheGrainsOwnFriction) {
    // A no-slip floor resists at least with tan(theta) (theta = 25 deg: 9.8 mm from 0.3 m/s), also a
    // stretched row at the tension cut-off; a free-slip floor lets them slide on.
    const double v0 = 0.3, g = 9.81, mu = std::tan(25.0 * std::numbers::pi / 180.0);
    for (const double stretch : {0.0, 10.0})
        for (const auto& [d, v] : slide({}, stretch > 0.0 ? 0.004 : 0.012, v0, stretch, 0.2)) {
            const double v_start = v0 + stretch * 0.028; // the fastest grain of the stretched row
            EXPECT_LE(d, v_start * v_start / (2.0 * mu * g) * 1.05) << "stretch " << stretch;
            EXPECT_LT(v, 1e-3) << "stretch " << stretch;
        }
    for (const auto& [d, v] : slide({"soil.wall_condition=free_slip"}, 0.012, v0, 0.0, 0.1)) {
        EXPECT_GT(d, 0.99 * v0 * 0.1);
        EXPECT_GT(v, 0.99 * v0);
    }
}

TEST(SoilWallBoundary, CoulombFloorFrictionCompletesTheResistanceWithoutReversingTheSlip) {
    const double mu = 0.5, dt = 1e-4;
    // sliding +x, the floor resists 1 m/s^2 of the Coulomb 5 m/s^2: 4 more against the slip
    EXPECT_DOUBLE_EQ(coulomb_floor_friction(0.2, -1.0, 10.0, mu, dt), -4.0);
    EXPECT_DOUBLE_EQ(coulomb_floor_friction(-0.2, 1.0, 10.0, mu, dt), 4.0); // mirrored
    // the floor already resists more than Coulomb, or pulls the particle down rather than holding it up
    EXPECT_DOUBLE_EQ(coulomb_floor_friction(0.2, -6.0, 10.0, mu, dt), 0.0);
    EXPECT_DOUBLE_EQ(coulomb_floor_friction(0.2, 0.0, -10.0, mu, dt), 0.0);
    // at rest: nothing added, the stress-borne traction stays as it is
    EXPECT_DOUBLE_EQ(coulomb_floor_friction(0.0, 3.0, 10.0, mu, dt), 0.0);
    // almost stopped: at most |v| / dt, so this step brings it to rest rather than backwards
    EXPECT_DOUBLE_EQ(coulomb_floor_friction(1e-5, 0.0, 10.0, mu, dt), -0.1);
    // the coefficient of a case: tan(phi_b), tan(theta) on a no-slip floor, none on a free-slip one
    SoilSpec s;
    s.friction_angle = 25.0;
    EXPECT_NEAR(floor_friction_coefficient(s), std::tan(25.0 * std::numbers::pi / 180.0), 1e-15);
    s.basal_friction = 10.0;
    EXPECT_NEAR(floor_friction_coefficient(s), std::tan(10.0 * std::numbers::pi / 180.0), 1e-15);
    s.basal_friction = 0.0;
    s.wall_condition = WallCondition::FreeSlip;
    EXPECT_EQ(floor_friction_coefficient(s), 0.0);
    s.wall_condition = WallCondition::NoSlip;
    s.floor_friction = false;
    EXPECT_EQ(floor_friction_coefficient(s), 0.0);
}

TEST(SoilSolver, PackingDilatancyReadsTheSkeletonsPackingWithinTheBoundsOfEquationEight) {
    // soil.dilatancy_fraction = packing: psi comes from rho / rho~_s, which changes only with the skeleton's
    // volume; the state of Eq. (8) relaxes with the plastic shear whatever the volume does (in water, where
    // drainage holds the volume, the two part: two_fluid_solver.hpp, docs/models.md section 3).
    auto loose = [](const std::string& mode) {
        return soil_case({"soil.youngs_modulus=1e6", "soil.dilatancy_model=critical_state",
                          "soil.initial_solid_fraction=0.55", "soil.equilibrium_solid_fraction=0.58",
                          "soil.dilatancy_fraction=" + mode});
    };
    const double grains = 2500.0;
    {
        Solver packing(solver_inputs(loose("packing")));
        packing.initialise();
        auto& s = packing.soil();
        s.rho[0] = 0.57 * grains; // compacted part of the way
        s.rho[1] = 0.40 * grains; // thinned at the tension cut-off: reads as the loosest packing, 0.55
        s.rho[2] = 0.62 * grains; // denser than phi_eq: reads as phi_eq (Eq. 8's phi never passes it)
        packing.state().solid_fraction[0] = 0.58; // the state has relaxed; the packing decides
        EXPECT_NEAR(packing.dilatancy_fraction(0), 0.57, 1e-12);
        EXPECT_NEAR(packing.dilatancy_fraction(1), 0.55, 1e-12);
        EXPECT_NEAR(packing.dilatancy_fraction(2), 0.58, 1e-12);

        Solver state(solver_inputs(loose("state")));
        state.initialise();
        state.soil().rho[0] = 0.57 * grains;
        state.state().solid_fraction[0] = 0.575;
        EXPECT_NEAR(state.dilatancy_fraction(0), 0.575, 1e-12) << "the default reads the state of Eq. (8)";
    }
    // Dry, i.e. drained: the eq8 potential makes the skeleton's volume follow Eq. (8), so where the column
    // shears its packing compacts as the state does.
    Solver packing(solver_inputs(loose("packing")));
    packing.initialise();
    packing.release();
    while (packing.time() < 0.05)
        packing.step(0.05 - packing.time());
    const auto& s = packing.soil();
    double dpacking = 0, dstate = 0;
    int sheared = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (packing.state().plastic_strain[i] < 0.05) continue;
        ++sheared;
        dpacking += s.rho[i] / grains - 0.55;
        dstate += packing.state().solid_fraction[i] - 0.55;
    }
    ASSERT_GT(sheared, 10);
    // Measured: +0.0047 against the state's +0.0115 (dx = 4 mm, 0.05 s): SPH continuity also thins the
    // stretched flow, so the packing lags the state even drained, but it compacts.
    EXPECT_GT(dpacking / sheared, 0.002)
        << "the sheared skeleton compacted (state: " << dstate / sheared << ")";
    EXPECT_GT(dstate, dpacking);
}

TEST(SoilSolver, SoilCourantNumberSetsTheSoilsStepApartFromTheWaters) {
    // sph.soil_cfl = 0 (default) takes sph.cfl; given, it alone scales the soil's elastic limit.
    EXPECT_DOUBLE_EQ(soil_case().soil_cfl, 0.2);
    Solver same(solver_inputs(soil_case()));
    Solver half(solver_inputs(soil_case({"sph.soil_cfl=0.1"})));
    same.initialise();
    half.initialise();
    EXPECT_EQ(soil_case({"sph.soil_cfl=0.1"}).cfl, 0.2);
    EXPECT_NEAR(half.stable_dt() / same.stable_dt(), 0.5, 1e-12);
}

namespace {
/// A second constitutive law for the interface test: Hooke's law on the Jaumann rate, which never yields.
struct ElasticLaw {
    using State = SoilState<double>;
    DruckerPrager<double> hooke;
    [[nodiscard]] double elastic_wave_speed(double rho) const { return hooke.elastic_wave_speed(rho); }
    [[nodiscard]] double friction_angle() const { return hooke.friction_angle; }
    void append_at_rest(State& s, double depth, double unit_weight) const {
        s.append(hooke.geostatic_stress(depth, unit_weight), 0.0, 0.6);
    }
    void compute_stress(State& s, std::size_t i, const VelocityGradient<2, double>& L, double,
                        double dt) const {
        s.stress[i] = rotate(s.stress[i], spin(L), dt) + hooke.elastic_increment(strain_rate(L) * dt);
    }
    void reset_history(State& s) const { std::fill(s.plastic_strain.begin(), s.plastic_strain.end(), 0.0); }
    [[nodiscard]] double dilatancy_fraction(const State& s, std::size_t i, double) const {
        return s.solid_fraction[i];
    }
};
static_assert(ConstitutiveLaw<ElasticLaw, double>);
static_assert(ConstitutiveLaw<DruckerPragerSkeleton<double>, double>);
} // namespace

TEST(SoilSolver, TakesItsConstitutiveLawAsAType) {
    // The same column and numerics with two laws: the paper's skeleton flows out of the opened gate (see
    // ReleasedColumnFlowsOutAndKeepsItsMass); an elastic solid of the same stiffness stands, sagging by
    // its elastic strain only.
    const SolverInputs in = solver_inputs(soil_case({"soil.youngs_modulus=1e6"}));
    const DruckerPragerSkeleton<double> paper(skeleton_law_input<double>(in.soil));
    SoilSolver<2, double, CubicSpline<2, double>, ElasticLaw> elastic(in.tank, in.soil,
                                                                      ElasticLaw{paper.yield_model()});
    Solver plastic(in);
    // How far the front particle moves out in 0.1 s.
    auto advance = [](auto& solver) {
        auto front = [&solver] {
            double xmax = 0.0;
            for (std::size_t i = 0; i < solver.soil().size(); ++i)
                xmax = std::max(xmax, solver.soil().x[0][i]);
            return xmax;
        };
        solver.initialise();
        const double x0 = front();
        solver.release();
        while (solver.time() < 0.1)
            solver.step(0.1 - solver.time());
        EXPECT_TRUE(solver.find_non_finite().empty());
        return front() - x0;
    };
    EXPECT_LT(advance(elastic), 0.001) << "m; an elastic column of E = 1 MPa bulges by its strain only";
    EXPECT_GT(advance(plastic), 0.01) << "m; the Drucker-Prager column flows out";
    EXPECT_EQ(elastic.law().friction_angle(), paper.friction_angle());
}
