#include "granval/compare/align.hpp"
#include "granval/compare/compare.hpp"
#include "granval/compare/scores.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/error.hpp"
#include "synthetic.hpp"
#include "test_util.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace granval::compare;
using granval::ProfileSeries;
using granval::compare::testing::SyntheticCollapse;

using granval::compare::testing::error_of;

TEST(Align, GateFrameMirrorsASeriesThatFlowsTowardsMinusX) {
    ProfileSeries s;
    s.x = {0.0, 0.1, 0.2, 0.3};
    s.t = {0.0};
    s.h = {0.0, 0.1, 0.2, 0.3};
    s.front = {0.05};
    s.gate_x = 0.2;
    s.flow_direction = -1;
    const ProfileSeries g = to_gate_frame(s);
    EXPECT_EQ(g.flow_direction, 1);
    EXPECT_DOUBLE_EQ(g.gate_x, 0.0);
    ASSERT_EQ(g.x.size(), 4u);
    EXPECT_NEAR(g.x[0], -0.1, 1e-15);
    EXPECT_NEAR(g.x[3], 0.2, 1e-15);
    EXPECT_DOUBLE_EQ(g.h[0], 0.3); // the sample at lab x = 0.3 is 0.1 behind the gate
    EXPECT_DOUBLE_EQ(g.h[3], 0.0);
    EXPECT_NEAR(g.front[0], 0.15, 1e-15); // runout
}

TEST(Align, ResamplingIsLinearAndUnknownOutside) {
    ProfileSeries s;
    s.x = {0.0, 1.0, 2.0};
    s.t = {0.0, 1.0};
    s.h = {0.0, 1.0, 2.0, 2.0, 3.0, 4.0};
    s.front = {1.0, 2.0};
    const ProfileSeries r = resample_x(s, {0.5, 1.5, 2.5});
    EXPECT_DOUBLE_EQ(r.h[0], 0.5);
    EXPECT_DOUBLE_EQ(r.h[1], 1.5);
    EXPECT_TRUE(std::isnan(r.h[2]));
    EXPECT_DOUBLE_EQ(r.h[3], 2.5);
    const ProfileSeries q = resample_t(s, {0.25, 1.5});
    EXPECT_DOUBLE_EQ(q.h[1], 1.5);
    EXPECT_DOUBLE_EQ(q.front[0], 1.25);
    EXPECT_TRUE(std::isnan(q.h[3]));
    const ProfileSeries shifted = resample_t(s, {1.0}, 0.5); // the profile of t - 0.5
    EXPECT_DOUBLE_EQ(shifted.h[1], 2.0);
}

TEST(Align, SameCollapseFilmedTheOtherWayScoresZero) {
    auto [e, s] = granval::compare::testing::mirrored_pair();
    e.nx = s.nx = 351; // 1 mm, so both grids share the gate-frame positions
    const Comparison c = compare_series(e.series(), s.series(), {}, "exp", "sim");
    EXPECT_NE(c.aligned.exp_flow_direction, c.aligned.sim_flow_direction);
    EXPECT_LT(c.value("nrmse_h"), 0.02); // only time interpolation of the simulation's 100 fps differs
    EXPECT_NEAR(c.value("runout_error"), 0.0, 1e-3);
    EXPECT_NEAR(c.value("final_height_error"), 0.0, 1e-3);
}

TEST(Align, AlignedTimesAreTheExperimentFramesInTheOverlap) {
    SyntheticCollapse e;
    e.duration = 1.0;
    SyntheticCollapse s = e;
    s.source = "simulation";
    s.duration = 0.5;
    s.frame_interval = 0.01;
    const Aligned a = align(e.series(), s.series(), {}, "exp", "sim");
    ASSERT_FALSE(a.t.empty());
    EXPECT_DOUBLE_EQ(a.t.front(), 0.0);
    EXPECT_NEAR(a.t.back(), 0.5, 1e-12);
    EXPECT_NEAR(a.t[1] - a.t[0], 0.002, 1e-12);
}

TEST(Align, LagFitRecoversAKnownLagAndIsNotApplied) {
    SyntheticCollapse e;
    e.delay = 0.02; // the experiment's collapse starts 20 ms after its detected release
    e.duration = 0.8;
    SyntheticCollapse s = e;
    s.source = "simulation";
    s.delay = 0.0;
    CompareOptions opt;
    opt.align.lag_range = 0.05;
    const Comparison c = compare_series(e.series(), s.series(), opt, "exp", "sim");
    ASSERT_TRUE(c.aligned.lag.fitted);
    EXPECT_NEAR(c.aligned.lag.lag, 0.02, 0.002);
    EXPECT_LT(c.aligned.lag.rmse_at_lag, 0.2 * c.aligned.lag.rmse_at_zero);
    // The scores are those at zero lag.
    const Comparison unfit = compare_series(e.series(), s.series(), {}, "exp", "sim");
    EXPECT_DOUBLE_EQ(c.value("nrmse_h"), unfit.value("nrmse_h"));
    EXPECT_GT(c.value("nrmse_h"), 0.0);
}

namespace {
// An experiment of `duration` s and a simulation of the same collapse, slower (e-folding time
// sim_time_scale).
std::pair<ProfileSeries, ProfileSeries> slower_simulation(double duration, double sim_time_scale) {
    SyntheticCollapse e;
    e.duration = duration;
    SyntheticCollapse s = e;
    s.source = "simulation";
    s.time_scale = sim_time_scale;
    return {e.series(), s.series()};
}
} // namespace

TEST(Align, CollapseDurationIsTheCoreDefinition) {
    const auto [es, ss] = slower_simulation(1.5, 0.2);
    const Comparison c = compare_series(es, ss, {}, "exp", "sim");
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_exp"), granval::collapse_duration(es).duration);
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_sim"), granval::collapse_duration(ss).duration);
    EXPECT_GT(c.value("collapse_duration_sim"), c.value("collapse_duration_exp"));
}

TEST(Align, OneDurationThresholdForBothAndTheDurationsAtHalfAndTwiceIt) {
    const auto [es, ss] = slower_simulation(2.0, 0.25);
    CompareOptions opt;
    opt.collapse.threshold = 0.02;
    const Comparison c = compare_series(es, ss, opt, "exp", "sim");
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_threshold"), 0.02);
    auto at = [](const ProfileSeries& p, double thr) {
        granval::CollapseDurationOptions o;
        o.threshold = thr;
        return granval::collapse_duration(p, o).duration;
    };
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_exp"), at(es, 0.02));
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_sim"), at(ss, 0.02));
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_exp_at_half_threshold"), at(es, 0.01));
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_sim_at_half_threshold"), at(ss, 0.01));
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_exp_at_twice_threshold"), at(es, 0.04));
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_sim_at_twice_threshold"), at(ss, 0.04));
    // An exponential approach: a stricter "negligible" ends it later, for both series.
    for (const char* side : {"exp", "sim"}) {
        const std::string k = std::string("collapse_duration_") + side;
        EXPECT_GT(c.value(k + "_at_half_threshold"), c.value(k)) << side;
        EXPECT_GT(c.value(k), c.value(k + "_at_twice_threshold")) << side;
    }
    EXPECT_DOUBLE_EQ(c.value("collapse_duration_error"),
                     (c.value("collapse_duration_sim") - c.value("collapse_duration_exp")) /
                         c.value("collapse_duration_exp"));
}

TEST(Align, NonOverlappingTimesAreAnErrorNamingBothRanges) {
    SyntheticCollapse e;
    ProfileSeries es = e.series();
    SyntheticCollapse s = e;
    s.source = "simulation";
    ProfileSeries ss = s.series();
    for (double& t : ss.t)
        t += 5.0;
    const std::string msg = error_of([&] { align(es, ss, {}, "exp.h5", "sim.h5"); });
    EXPECT_NE(msg.find("time ranges"), std::string::npos) << msg;
    EXPECT_NE(msg.find("exp.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("sim.h5"), std::string::npos) << msg;
}

TEST(Align, InputsSwappedAreAnError) {
    SyntheticCollapse e;
    const ProfileSeries es = e.series();
    const std::string msg = error_of([&] { align(es, es, {}, "a.h5", "b.h5"); });
    EXPECT_NE(msg.find("'simulation'"), std::string::npos) << msg;
}

TEST(Coverage, MissingSimulationDataIsInsufficientNotAgreement) {
    // The simulation known only in its first and last output: every score would read as agreement on the
    // two frames left. Each score carries the fraction of samples finite in both, and the verdict says the
    // data are insufficient.
    auto [e, s] = granval::compare::testing::mirrored_pair();
    e.nx = s.nx = 351;
    const ProfileSeries es = e.series();
    ProfileSeries ss = s.series();
    const Comparison whole = compare_series(es, ss, {}, "exp", "sim");
    EXPECT_DOUBLE_EQ(whole.find("nrmse_h")->coverage, coverage(whole.aligned).samples);
    EXPECT_GT(coverage(whole.aligned).samples, 0.99);
    for (std::size_t it = 1; it + 1 < ss.nt(); ++it) {
        for (std::size_t ix = 0; ix < ss.nx(); ++ix)
            ss.h[it * ss.nx() + ix] = std::nan("");
        ss.front[it] = std::nan("");
    }
    const Comparison holed = compare_series(es, ss, {}, "exp", "sim");
    const Coverage cov = coverage(holed.aligned);
    EXPECT_LT(cov.samples, 0.1);
    EXPECT_LT(cov.fronts, 0.1);
    EXPECT_DOUBLE_EQ(holed.find("nrmse_h")->coverage, cov.samples);
    EXPECT_DOUBLE_EQ(holed.find("runout_error")->coverage, cov.fronts);

    Tolerances tol;
    for (const std::string& k : judged_metrics())
        tol.max.emplace_back(k, 1e9);
    tol.min_coverage = 0.8;
    EXPECT_EQ(make_scores("c", whole, nullptr, &tol, {}, es, ss).verdict(), "pass");
    const Scores sc = make_scores("c", holed, nullptr, &tol, {}, es, ss);
    EXPECT_EQ(sc.verdict(), "insufficient data");
    EXPECT_LT(sc.find("area_error")->coverage, 0.1);
    tol.min_coverage = 0.0;
    EXPECT_NE(make_scores("c", holed, nullptr, &tol, {}, es, ss).verdict(), "insufficient data");
    // scores.json carries the coverage and the minimum.
    const Scores back = scores_from_json(to_json(sc), "scores");
    EXPECT_EQ(back.verdict(), "insufficient data");
    EXPECT_DOUBLE_EQ(back.find("nrmse_h")->coverage, sc.find("nrmse_h")->coverage);
}

TEST(Align, AGridTooFineForMemoryIsRefusedBeforeItIsAllocated) {
    auto [e, s] = granval::compare::testing::mirrored_pair();
    CompareOptions opt;
    opt.align.dx = 1e-9;
    const std::string msg = error_of([&] { compare_series(e.series(), s.series(), opt, "exp", "sim"); });
    EXPECT_NE(msg.find("--grid-dx"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1e-09"), std::string::npos) << msg;
}

TEST(FrontStop, CompareGivesTheFrontBasedEndOfMotionOfBothAtOneCameraPixel) {
    // front(t) = R (1 - exp(-t/tau)) moves R exp(-t/tau) (1 - exp(-0.1/tau)) in 0.1 s: it falls below one
    // pixel D at t = tau ln(R (1 - exp(-0.1/tau)) / D).
    SyntheticCollapse e, s;
    e.duration = s.duration = 3.0;
    e.frame_interval = s.frame_interval = 0.01;
    s.source = "simulation";
    s.time_scale = 2 * e.time_scale;
    ProfileSeries es = e.series();
    es.provenance["pixel_size_m"] = "2e-4";
    const Comparison c = compare_series(es, s.series(), {}, "exp", "sim");
    const double D = 2e-4;
    EXPECT_DOUBLE_EQ(c.value("front_stop_distance"), D);
    auto expected = [&](double tau) {
        return tau * std::log(e.final_runout * (1.0 - std::exp(-0.1 / tau)) / D);
    };
    EXPECT_NEAR(c.value("front_stop_exp"), expected(e.time_scale), 0.011);
    EXPECT_NEAR(c.value("front_stop_sim"), expected(s.time_scale), 0.011);
    EXPECT_NEAR(c.value("front_stop_error"), c.value("front_stop_sim") / c.value("front_stop_exp") - 1.0,
                1e-12);
    // Without a pixel size the experiment's x spacing is the pixel; a given distance overrides both.
    const Comparison grid = compare_series(e.series(), s.series(), {}, "exp", "sim");
    EXPECT_NEAR(grid.value("front_stop_distance"), std::abs(e.series().x[1] - e.series().x[0]), 1e-15);
    CompareOptions opt;
    opt.front_stop.distance = 0.005;
    EXPECT_DOUBLE_EQ(compare_series(es, s.series(), opt, "exp", "sim").value("front_stop_distance"), 0.005);
}
