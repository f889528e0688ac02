// Reliability through the real executable: a run killed with SIGKILL after its first periodic checkpoint
// resumes to the result of an uninterrupted run (dry and submerged), and --force starts a run whose estimate
// is above the limits, which without it is refused before anything is written.
#include "cli_helpers.hpp"
#include "granval/core/profile_series.hpp"

#include <cstring>
#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace granval::test;

namespace {

// Runs `args` whole into one folder, and again into another killed (-9) once checkpoint.h5 exists, then
// resumed; the two profile series and diagnostics must be bitwise equal.
void expect_kill_and_resume_equal(const std::string& name, const std::string& args) {
    const fs::path whole = fresh_dir(name + "_whole"), cut = fresh_dir(name + "_cut");
    const Result w = run(args + " --out " + whole.string());
    ASSERT_EQ(w.code, 0) << w.output;
    const int code = run_and_interrupt(args + " --out " + cut.string(), cut / "checkpoint.h5", 0.05, SIGKILL);
    ASSERT_EQ(code, 128 + SIGKILL) << "the run ended before the kill";
    ASSERT_TRUE(fs::exists(cut / "checkpoint.h5"));
    const Result resumed = run(args + " --resume --out " + cut.string());
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    const granval::ProfileSeries a = granval::read_profile_series(whole / "profiles.h5");
    const granval::ProfileSeries b = granval::read_profile_series(cut / "profiles.h5");
    ASSERT_EQ(a.t, b.t);
    ASSERT_EQ(a.h.size(), b.h.size());
    EXPECT_EQ(std::memcmp(a.h.data(), b.h.data(), a.h.size() * sizeof(double)), 0)
        << "the resumed profiles differ from the uninterrupted run's";
    EXPECT_EQ(std::memcmp(a.front.data(), b.front.data(), a.front.size() * sizeof(double)), 0);
    const auto da = read_csv(whole / "diagnostics.csv"), db = read_csv(cut / "diagnostics.csv");
    for (const char* column : {"t", "dt", "kinetic_energy", "front_x"})
        EXPECT_EQ(da.at(column), db.at(column)) << column;
}

} // namespace

TEST(Reliability, DryRunKilledAfterACheckpointResumesBitwiseEqual) {
    // A periodic checkpoint every 0.05 s of wall time, so that one exists early on any machine.
    expect_kill_and_resume_equal("kill_dry",
                                 "simulate " + source("data/cases/dry_loose.toml") +
                                     " --dx 0.004 --end-time 0.01 --quiet --set output.particles=false"
                                     " --set output.checkpoint_interval=0.05");
}

TEST(Reliability, SubmergedRunKilledAfterACheckpointResumesBitwiseEqual) {
    expect_kill_and_resume_equal("kill_submerged",
                                 "simulate " + source("data/cases/glycerine_loose.toml") +
                                     " --dx 0.008 --end-time 0.003 --quiet --set output.particles=false"
                                     " --set output.checkpoint_interval=0.05");
}

TEST(Reliability, ForceStartsARunAboveTheLimitsThatIsOtherwiseRefused) {
    // 0.2 s of output every 1e-6 s: 2e5 outputs, above the limit of 1e5.
    const std::string args = "simulate " + source("data/cases/dambreak.toml") +
                             " --dx 0.01 --end-time 0.2 --quiet --set output.particles=false"
                             " --set output.interval=1e-6";
    const fs::path refused = fresh_dir("force_refused");
    const Result r = run(args + " --out " + refused.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("above the limit"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(refused / "case.resolved.toml")) << "a refused run wrote its folder";
    // With --force it starts (its resolved case is written before the first step); interrupted there.
    const fs::path forced = fresh_dir("force_started");
    const int code =
        run_and_interrupt(args + " --force --out " + forced.string(), forced / "case.resolved.toml", 0.2);
    EXPECT_TRUE(code == 130 || code == 0) << "exit " << code;
    EXPECT_TRUE(fs::exists(forced / "case.resolved.toml"));
}
