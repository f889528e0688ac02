// `granval simulate` end to end: the dam break against Martin & Moyce (1952), the hydrostatic tank, the
// output folder, interruption and resume, and every bad-input path.
#include "../file_size_limit.hpp"
#include "cli_helpers.hpp"
#include "granval/core/json.hpp"
#include "granval/core/profile_series.hpp"
#include "martin_moyce.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace granval::test;
namespace fs = std::filesystem;


TEST(Simulate, DamBreakCoarseFollowsMartinMoyce) {
    const fs::path out = fresh_dir("dambreak");
    const Result r = run("simulate " + source("data/cases/dambreak.toml") + " --out " + out.string() +
                         " --dx 0.0028575 --quiet --set output.particles=false");
    ASSERT_EQ(r.code, 0) << r.output;
    const FrontError e = martin_moyce_error(out / "diagnostics.csv", 0.05715, "2.25", 3.0);
    RecordProperty("raw_rms", std::to_string(e.raw_rms));
    RecordProperty("lag", std::to_string(e.lag));
    RecordProperty("lag_rms", std::to_string(e.lag_rms));
    // docs/validation.md: the model runs ahead of the data by a release lag; the shape of Z(T) is matched.
    EXPECT_LE(e.lag_rms, 0.08) << "lag " << e.lag;
    EXPECT_LE(e.lag, 0.3);
    EXPECT_LE(e.raw_rms, 0.12);
    std::cout << "dam break a/dx = 20: RMS relative error " << 100 * e.raw_rms << " % raw, " << 100 * e.lag_rms
              << " % with a release lag of T = " << e.lag << "\n";
    // the profile series of the contract
    const granval::ProfileSeries p = granval::read_profile_series(out / "profiles.h5");
    EXPECT_EQ(p.source, "simulation");
    EXPECT_NEAR(p.gate_x, 0.05715, 1e-12);
    EXPECT_NEAR(p.front.front(), 0.05715, 1e-9);
    EXPECT_GT(p.front.back(), 3.0 * 0.05715);
    EXPECT_NEAR(p.h_at(0, 0), 0.1143, 1e-9);
}

TEST(Simulate, HydrostaticTankStaysAtRest) {
    const fs::path out = fresh_dir("hydrostatic");
    const Result r = run("simulate " + source("data/cases/hydrostatic_tank.toml") + " --out " + out.string() +
                         " --dx 0.005 --end-time 0.6 --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto probes = read_csv(out / "probes.csv");
    for (double p : probes.at("pressure_0")) EXPECT_NEAR(p, 1000.0 * 9.81 * 0.05, 0.02 * 490.5);
    const auto diag = read_csv(out / "diagnostics.csv");
    for (double v : diag.at("max_speed")) EXPECT_LT(v, 0.01 * std::sqrt(9.81 * 0.1));
}

TEST(Simulate, WritesACompleteRunFolder) {
    const fs::path out = fresh_dir("folder");
    const Result r = run("simulate " + source("data/cases/dambreak.toml") + " --out " + out.string() +
                         " --dx 0.005 --end-time 0.02 --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"case.resolved.toml", "particles.h5", "particles.xdmf", "profiles.h5", "diagnostics.csv", "run.json"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".partial") << e.path();
    EXPECT_NE(read_text(out / "run.json").find("\"status\": \"complete\""), std::string::npos);
    const std::string xdmf = read_text(out / "particles.xdmf");
    EXPECT_NE(xdmf.find("CollectionType=\"Temporal\""), std::string::npos);
    EXPECT_NE(xdmf.find("particles.h5:/snapshots/000008/fluid/velocity"), std::string::npos);
    const auto diag = read_csv(out / "diagnostics.csv");
    for (const char* c : {"step", "t", "dt", "kinetic_energy", "max_speed", "front_x", "wall_time"}) EXPECT_TRUE(diag.count(c)) << c;
    // The resolved case reproduces the run.
    const fs::path again = fresh_dir("folder_again");
    ASSERT_EQ(run("simulate " + (out / "case.resolved.toml").string() + " --out " + again.string() + " --quiet").code, 0);
    EXPECT_EQ(read_csv(again / "diagnostics.csv").at("front_x"), diag.at("front_x"));
}

TEST(Simulate, InterruptedRunResumesToTheSameResult) {
    const std::string args = "simulate " + source("data/cases/dambreak.toml") + " --dx 0.003 --end-time 0.3 --quiet";
    const fs::path whole = fresh_dir("whole"), cut = fresh_dir("cut");
    ASSERT_EQ(run(args + " --set output.particles=false --out " + whole.string()).code, 0);
    // SIGINT once the run is under way (its resolved case is written before the first step): a checkpoint is
    // written and the exit code is 130.
    const int code = run_and_interrupt(args + " --set output.particles=false --out " + cut.string(),
                                       cut / "case.resolved.toml", 0.3);
    if (code == 0) GTEST_SKIP() << "the run finished before the signal; nothing to resume";
    ASSERT_EQ(code, 130);
    ASSERT_TRUE(fs::exists(cut / "checkpoint.h5"));
    EXPECT_NE(read_text(cut / "run.json").find("interrupted"), std::string::npos);
    const Result resumed = run(args + " --set output.particles=false --resume --out " + cut.string());
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_FALSE(fs::exists(cut / "checkpoint.h5"));
    const auto a = read_csv(whole / "diagnostics.csv"), b = read_csv(cut / "diagnostics.csv");
    ASSERT_EQ(a.at("t").size(), b.at("t").size());
    for (std::size_t i = 0; i < a.at("t").size(); ++i) {
        // Equal to round-off: the SIMD reductions may peel a different number of iterations when the arrays
        // sit at other addresses after the restart, which reorders sums in the last bits.
        EXPECT_NEAR(a.at("front_x")[i], b.at("front_x")[i], 1e-12) << i;
        EXPECT_NEAR(a.at("kinetic_energy")[i], b.at("kinetic_energy")[i], 1e-10 * a.at("kinetic_energy")[i]) << i;
    }
    // A changed case is refused, and leaves the folder's resolved case as it was.
    const std::string resolved = read_text(cut / "case.resolved.toml");
    const Result changed = run(args + " --set sph.artificial_viscosity=0.5 --resume --out " + cut.string());
    EXPECT_NE(changed.code, 0);
    EXPECT_EQ(read_text(cut / "case.resolved.toml"), resolved);
}

TEST(Simulate, RunThatLosesParticlesStopsWithWhenWhereAndKeepsItsOutput) {
    const fs::path out = fresh_dir("escape");
    // A tank 7 cm long with walls barely above the column: the surge runs up the right wall, over it and
    // down outside the tank, out of the domain.
    const Result r = run("simulate " + source("data/cases/dambreak.toml") + " --out " + out.string() +
                         " --dx 0.004 --quiet --set tank.length=0.07 --set tank.height=0.115 --end-time 1.0");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("stopped at step"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fluid particle"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(" t = "), std::string::npos) << r.output;
    EXPECT_NE(read_text(out / "run.json").find("\"status\": \"failed\""), std::string::npos);
    EXPECT_TRUE(fs::exists(out / "diagnostics.csv"));
}

TEST(Simulate, BadInputFailsWithAClearMessage) {
    const std::string db = source("data/cases/dambreak.toml");
    const fs::path out = fresh_dir("bad");
    struct Case {
        std::string args, expect;
    };
    const std::vector<Case> cases = {
        {"simulate /nonexistent/case.toml --out " + out.string(), "/nonexistent/case.toml"},
        {"simulate " + db + " --out " + out.string() + " --set sph.dxx=0.01", "unknown key 'sph.dxx'"},
        {"simulate " + db + " --out " + out.string() + " --set sph.dx=abc", "'sph.dx'"},
        {"simulate " + db + " --out " + out.string() + " --dx 1.0", "no water particle"},
        {"simulate " + db + " --out " + out.string() + " --dx 1e-5", "above the limit"},
        {"simulate " + db + " --out " + out.string() + " --end-time -1", "'time.end'"},
        {"simulate " + db + " --out " + out.string() + " --end-time 0", "'time.end'"},
        {"simulate " + db + " --out " + out.string() + " --dx 0", "'sph.dx'"},
        {"simulate " + db + " --out " + out.string() + " --set time.end=inf", "'time.end'"},
        {"simulate " + db + " --out " + out.string() + " --set output.interval=1e-12", "output.interval"},
        {"simulate " + db + " --out " + out.string() + " --set output.profile_dx=1e-8", "output.profile_dx"},
        {"simulate " + db + " --out /proc/granval-cannot-write", "/proc/granval-cannot-write"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_NE(r.code, 0) << c.args;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(fs::exists(out / "run.json")) << c.args;
    }
}

TEST(Simulate, TheFinalStateIsWrittenAtTheEndTime) {
    // An end time that is not a multiple of output.interval (0.0025 s), and one below it: the last output of
    // profiles, diagnostics and run.json is the end time.
    for (const char* end : {"0.0037", "0.001"}) {
        const fs::path out = fresh_dir("final_state");
        const Result r = run("simulate " + source("data/cases/dambreak.toml") + " --out " + out.string() +
                             " --dx 0.005 --quiet --set output.particles=false --end-time " + end +
                             " --set 'case.name=\"tab\\there\"'");
        ASSERT_EQ(r.code, 0) << r.output;
        const double t_end = std::stod(end);
        const granval::ProfileSeries p = granval::read_profile_series(out / "profiles.h5");
        EXPECT_NEAR(p.t.back(), t_end, 1e-12) << end;
        EXPECT_NEAR(read_csv(out / "diagnostics.csv").at("t").back(), t_end, 1e-12) << end;
        // run.json is valid JSON also with a tab in the case name, and ends at the end time.
        const granval::Json js = granval::Json::parse(read_text(out / "run.json"), "run.json");
        EXPECT_EQ(js.at("case").string(), "tab\there");
        EXPECT_NEAR(js.at("time").number(), t_end, 1e-12) << end;
    }
}

TEST(Simulate, AFailedWriteNamesTheFileAndLeavesNothingIncomplete) {
    // A file-size limit of 100 KiB (a full disk fails alike): the snapshots do not fit. The run stops with
    // the file and the cause, exit 2, no crash, and what carries a final name reads back.
    const fs::path out = fresh_dir("file_limit");
    const Result r = run_with_file_limit("simulate " + source("data/cases/dambreak.toml") + " --out " +
                                             out.string() + " --dx 0.005 --end-time 0.02 --quiet",
                                         100);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("particles.h5"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out / "particles.h5")) << "an incomplete snapshot file under its final name";
    EXPECT_FALSE(fs::exists(out / "particles.xdmf"));
    if (fs::exists(out / "profiles.h5")) {
        EXPECT_NO_THROW(granval::read_profile_series(out / "profiles.h5"));
    }
    EXPECT_NE(read_text(out / "run.json").find("\"status\": \"failed\""), std::string::npos);
}

TEST(Simulate, AnInterruptionWhoseCheckpointCannotBeWrittenSaysSo) {
    // Ctrl-C under a file-size limit the checkpoint does not fit: no "checkpoint written", exit 2, and the
    // message says that no checkpoint exists.
    const fs::path out = fresh_dir("interrupt_limit");
    int code = 0;
    {
        const FileSizeLimit limit(32 * 1024); // inherited by the child
        code = run_and_interrupt(
            "simulate " + source("data/cases/dambreak.toml") +
                " --dx 0.003 --end-time 0.3 --quiet --set output.particles=false --out " + out.string(),
            out / "case.resolved.toml", 0.3);
    }
    if (code == 0) GTEST_SKIP() << "the run finished before the signal";
    EXPECT_EQ(code, 2);
    EXPECT_FALSE(fs::exists(out / "checkpoint.h5"));
    const std::string js = read_text(out / "run.json");
    if (!js.empty()) {
        EXPECT_NE(js.find("checkpoint not written"), std::string::npos) << js;
    }
}
