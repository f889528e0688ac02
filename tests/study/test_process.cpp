#include "granval/study/process.hpp"
#include "granval/study/sweep.hpp"
#include "granval/core/error.hpp"
#include "test_util.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <gtest/gtest.h>

using namespace granval::study;
namespace fs = std::filesystem;
using granval::compare::testing::fresh_dir;

namespace {
std::vector<std::string> sh(const std::string& script) {
    return {"/bin/sh", "-c", script};
}
} // namespace

TEST(Process, RunCommandReturnsTheExitStatusAndLogs) {
    const fs::path d = fresh_dir("run");
    EXPECT_EQ(run_command(sh("echo hello; exit 3"), d / "log.txt"), 3);
    std::ifstream in(d / "log.txt");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "hello");
    EXPECT_EQ(run_command(sh("kill -9 $$")), 128 + 9);
    EXPECT_THROW(run_command({"/no/such/program"}), granval::Error);
    EXPECT_TRUE(fs::exists(self_executable()));
}

TEST(Process, JobsRunTheirStepsInOrderAndCompletedJobsAreSkipped) {
    const fs::path d = fresh_dir("jobs");
    std::vector<Job> jobs;
    for (int i = 0; i < 3; ++i) {
        const fs::path dir = d / ("run" + std::to_string(i));
        jobs.push_back(
            {"run" + std::to_string(i),
             dir,
             {sh("echo one >> " + (dir / "trace").string()), sh("echo two >> " + (dir / "trace").string())}});
    }
    jobs.push_back({"broken", d / "broken", {sh("exit 0"), sh("echo oops; exit 7"), sh("echo never")}});
    auto out = run_jobs(jobs, 2);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(out[static_cast<std::size_t>(i)].state, JobState::done);
        EXPECT_TRUE(fs::exists(jobs[static_cast<std::size_t>(i)].dir / kCompleteMarker));
        std::ifstream in(jobs[static_cast<std::size_t>(i)].dir / "trace");
        std::string a, b;
        in >> a >> b;
        EXPECT_EQ(a + b, "onetwo");
    }
    EXPECT_EQ(out[3].state, JobState::failed);
    EXPECT_EQ(out[3].exit_code, 7);
    EXPECT_EQ(out[3].failed_step, 1u);
    EXPECT_TRUE(fs::exists(jobs[3].dir / kFailedMarker));
    EXPECT_FALSE(fs::exists(jobs[3].dir / kCompleteMarker));
    // Again: the three done are skipped, the broken one is retried.
    out = run_jobs(jobs, 2);
    for (int i = 0; i < 3; ++i)
        EXPECT_EQ(out[static_cast<std::size_t>(i)].state, JobState::skipped);
    EXPECT_EQ(out[3].state, JobState::failed);
}

TEST(Process, JobsRunInParallel) {
    const fs::path d = fresh_dir("parallel");
    std::vector<Job> jobs;
    for (int i = 0; i < 4; ++i)
        jobs.push_back({"s" + std::to_string(i), d / ("s" + std::to_string(i)), {sh("sleep 0.4")}});
    const auto t0 = std::chrono::steady_clock::now();
    run_jobs(jobs, 4);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 1.2); // sequentially 1.6 s
}

TEST(Process, RanksTakeDisjointSharesThatCoverEveryRun) {
    EXPECT_EQ(share_of(10, {1, 3}), (std::vector<std::size_t>{1, 4, 7}));
    std::vector<int> seen(10, 0);
    for (int r = 0; r < 3; ++r)
        for (std::size_t i : share_of(10, {r, 3}))
            ++seen[i];
    for (int n : seen)
        EXPECT_EQ(n, 1);
    setenv("OMPI_COMM_WORLD_RANK", "2", 1);
    setenv("OMPI_COMM_WORLD_SIZE", "4", 1);
    const RankShare s = rank_share_from_env();
    EXPECT_EQ(s.rank, 2);
    EXPECT_EQ(s.size, 4);
    setenv("OMPI_COMM_WORLD_RANK", "4", 1);
    EXPECT_THROW(rank_share_from_env(), granval::Error);
    unsetenv("OMPI_COMM_WORLD_RANK");
    unsetenv("OMPI_COMM_WORLD_SIZE");
    EXPECT_EQ(rank_share_from_env().size, 1);
}

TEST(Sweep, ParametersListsRangesGridAndZip) {
    const SweepParameter k = parse_sweep_parameter("soil.k3=0.1,0.2");
    EXPECT_EQ(k.key, "soil.k3");
    EXPECT_EQ(k.values, (std::vector<std::string>{"0.1", "0.2"}));
    const SweepParameter phi = parse_sweep_parameter("soil.friction_angle=20:30:3");
    EXPECT_EQ(phi.values, (std::vector<std::string>{"20.0", "25.0", "30.0"}));
    const auto grid = expand_grid({k, phi});
    ASSERT_EQ(grid.size(), 6u);
    EXPECT_EQ(grid[1], (std::vector<std::string>{"soil.k3=0.1", "soil.friction_angle=25.0"}));
    EXPECT_THROW(expand_list({k, phi}), granval::Error);
    EXPECT_EQ(expand_list({k, parse_sweep_parameter("a.b=x,y")})[1],
              (std::vector<std::string>{"soil.k3=0.2", "a.b=y"}));
    EXPECT_EQ(run_name(3, grid[1]), "0003_k3=0.1_friction_angle=25.0");
    EXPECT_EQ(run_name(0, {"a.b=\"x y\""}), "0000_b=_x_y_");
    EXPECT_THROW(parse_sweep_parameter("k3=1,2"), granval::Error);
    EXPECT_THROW(parse_sweep_parameter("a.k=1:2"), granval::Error);
    EXPECT_THROW(parse_sweep_parameter("a.k=1,,2"), granval::Error);
}

TEST(Sweep, TableMarksMissingAndFailedRuns) {
    const fs::path d = fresh_dir("table");
    fs::create_directories(d / "0000_k=1");
    std::ofstream(d / "0000_k=1" / kFailedMarker) << "x";
    const std::string csv = sweep_table_csv({"0000_k=1", "0001_k=2"}, d, {{"a.k=1"}, {"a.k=2"}});
    EXPECT_NE(csv.find("run,a.k,state,verdict,nrmse_h"), std::string::npos) << csv;
    EXPECT_NE(csv.find("0000_k=1,1,failed"), std::string::npos) << csv;
    EXPECT_NE(csv.find("0001_k=2,2,missing"), std::string::npos) << csv;
}
