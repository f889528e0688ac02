// The run loop's guards with a stand-in solver: a time step that keeps shrinking stops the run with its
// reason (the minimum-dt stop), and a healthy one ends with the final state at the end time.
#include "granval/core/error.hpp"
#include "run_loop.hpp"

#include <cstdlib>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace {

using namespace granval::sph;

// Steps of `first` s, each `shrink` times the one before, capped by the time asked for.
struct StandInSolver {
    double first = 1e-3, shrink = 1.0;
    double t = 0, dt = 0, next = first;
    long n = 0;
    [[nodiscard]] double time() const { return t; }
    [[nodiscard]] long steps() const { return n; }
    [[nodiscard]] double last_dt() const { return dt; }
    void step(double allowed) {
        dt = std::min(next, allowed);
        t += dt;
        next *= shrink;
        ++n;
    }
    [[nodiscard]] std::string find_non_finite() const { return ""; }
};

struct StandInOwner {
    std::vector<double> outputs;
    std::string status, message;
    StandInSolver* solver = nullptr;
    void output(double) { outputs.push_back(solver->time()); }
    void write_checkpoint_now(std::size_t, double, double) {}
    [[nodiscard]] std::size_t particles() const { return 1; }
    RunSummary finish(const std::string& s, const std::string& m, double, long, double) {
        status = s;
        message = m;
        RunSummary r;
        r.status = s;
        r.time = solver->time();
        return r;
    }
};

CaseSpec spec_to(double end_time) {
    CaseSpec spec{};
    spec.end_time = end_time;
    spec.output_interval = 0.01;
    spec.checkpoint_interval = 600.0;
    return spec;
}

RunOptions quiet_options() {
    RunOptions opt;
    opt.quiet = true;
    std::string dir = (std::filesystem::temp_directory_path() / "granval_run_loop_XXXXXX").string();
    if (!mkdtemp(dir.data())) throw std::runtime_error("mkdtemp failed");
    opt.out_dir = dir;
    return opt;
}

} // namespace

TEST(RunLoop, ACollapsingTimeStepStopsTheRunWithItsReason) {
    StandInSolver solver;
    solver.shrink = 0.5; // dt halves every step: below 1e-3 of the first within eleven steps
    StandInOwner owner;
    owner.solver = &solver;
    const CaseSpec spec = spec_to(0.05);
    const RunOptions opt = quiet_options();
    std::string error;
    try {
        run_detail::time_loop(owner, solver, spec, opt, run_detail::RunClock{});
    } catch (const granval::Error& e) {
        error = e.what();
    }
    EXPECT_NE(error.find("the time step fell to"), std::string::npos) << error;
    EXPECT_NE(error.find("a run that went unstable needs a smaller sph.cfl or dx"), std::string::npos)
        << error;
    EXPECT_EQ(owner.status, "failed");
    EXPECT_LT(solver.steps(), 20);
    std::filesystem::remove_all(opt.out_dir);
}

TEST(RunLoop, ASteadyTimeStepRunsToTheEndTime) {
    StandInSolver solver; // the same loop, dt constant: the guard stays quiet
    StandInOwner owner;
    owner.solver = &solver;
    const CaseSpec spec = spec_to(0.0237);
    const RunOptions opt = quiet_options();
    const RunSummary s = run_detail::time_loop(owner, solver, spec, opt, run_detail::RunClock{});
    EXPECT_EQ(s.status, "complete");
    ASSERT_FALSE(owner.outputs.empty());
    EXPECT_NEAR(owner.outputs.back(), 0.0237, 1e-12);
    std::filesystem::remove_all(opt.out_dir);
}
