// Validation of the submerged collapse (docs/validation.md, "## Submerged collapse"): the behaviour Wang et
// al. (2017) report for the two-fluid model, issue by issue: a column behind its gate stays at rest, loose
// compacts (positive excess pore pressure) and dense dilates (negative), their collapse durations and ratio,
// the glycerine solution, K3 = 0 and a lower k. dx = 5 mm, Table I's E = 150 MPa as the case files give it
// (a reduced E = 15 MPa would have a 3.2x smaller numerical dissipation alpha c h); about 2.5 h on 2
// cores; not in CI (label validation). What passes and fails is recorded in docs/validation.md.
#include "cli_helpers.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numeric>

using namespace granval::test;
namespace fs = std::filesystem;

namespace {
struct CaseRun {
    std::map<std::string, std::vector<double>> diag;
    double duration = std::nan(""), runout = std::nan("");
    double early_excess = 0; ///< Pa, mean over the outputs in (0, 0.3] s of the column mean
};

double json_number(const std::string& js, const std::string& key) {
    const auto at = js.find("\"" + key + "\": ");
    if (at == std::string::npos) return std::nan("");
    const std::string rest = js.substr(at + key.size() + 4);
    return rest.rfind("null", 0) == 0 ? std::nan("") : std::stod(rest);
}

/// Mean of the column's mean excess pore pressure (Pa) over the outputs in (0, t_end] s; NaN if none.
double mean_excess(const std::map<std::string, std::vector<double>>& diag, double t_end) {
    const auto& t = diag.at("t");
    const auto& pe = diag.at("excess_pore_pressure_mean");
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] > 0 && t[k] <= t_end + 1e-9) sum += pe[k], ++n;
    return n > 0 ? sum / n : std::nan("");
}

CaseRun run_case(const std::string& name, const std::string& file, double end, const std::string& sets = "") {
    const fs::path out = fresh_dir("v2f_" + name);
    const Result r = run("simulate " + source("data/cases/" + file + ".toml") + " --out " + out.string() +
                         " --dx 0.005 --quiet --set output.particles=false --set output.interval=0.02"
                         " --set sph.threads=1 --end-time " +
                         std::to_string(end) + " " + sets);
    EXPECT_EQ(r.code, 0) << r.output;
    CaseRun run;
    run.diag = read_csv(out / "diagnostics.csv");
    const std::string js = read_text(out / "run.json");
    run.duration = json_number(js, "collapse_duration");
    run.runout = json_number(js, "runout");
    run.early_excess = mean_excess(run.diag, 0.3);
    std::cout << name << ": duration " << run.duration << " s, runout " << run.runout << ", excess 0-0.3 s "
              << run.early_excess << " Pa\n";
    return run;
}

/// Diagnostics column `key` at the output nearest time t (s).
double diag_at(const CaseRun& r, const std::string& key, double t) {
    const auto& ts = r.diag.at("t");
    std::size_t best = 0;
    for (std::size_t k = 0; k < ts.size(); ++k)
        if (std::abs(ts[k] - t) < std::abs(ts[best] - t)) best = k;
    return r.diag.at(key)[best];
}

/// Runout (x_front - L0) / L0 at the output nearest time t (s).
double runout_at(const CaseRun& r, double t) {
    return (diag_at(r, "front_x", t) - 0.06) / 0.06;
}

/// Compaction of the grains from the release to time t (the median packing's rise) per unit of k times the
/// column's mean excess pore pressure over that time (1 / (m/s Pa)): Darcy-limited consolidation makes it a
/// constant of the geometry (docs/validation.md, "Compaction is limited by drainage").
double compaction_per_drainage(const CaseRun& r, double k, double t) {
    const double compaction = diag_at(r, "soil_packing_median", t) - diag_at(r, "soil_packing_median", 0.0);
    return compaction / (k * mean_excess(r.diag, t) * t);
}
} // namespace

TEST(TwoFluidValidation, ColumnAtRestStaysAtRest) {
    const CaseRun r = run_case("at_rest", "water_dense_at_rest", 0.5);
    const auto& v = r.diag.at("max_speed");
    EXPECT_LT(*std::max_element(v.begin(), v.end()), 1e-3) << "m/s over 0.5 s";
    EXPECT_LT(std::abs(r.diag.at("excess_pore_pressure_mean").back()), 0.02 * 1000 * 9.81 * 0.1)
        << "Pa: ~0 against the 981 Pa hydrostatic pressure at the floor";
}

TEST(TwoFluidValidation, LooseAndDenseInWater) {
    const CaseRun loose = run_case("water_loose", "water_loose", 3.0);
    const CaseRun dense = run_case("water_dense", "water_dense", 8.0);
    EXPECT_GT(loose.early_excess, 0.0);
    EXPECT_LT(dense.early_excess, 0.0);
    EXPECT_GT(dense.diag.at("water_fraction_mean").back(), dense.diag.at("water_fraction_mean").front());
    EXPECT_NEAR(loose.duration, 2.41, 0.25 * 2.41)
        << "the paper's loose collapse in water (NaN: not settled)";
    EXPECT_NEAR(dense.duration, 3.95, 0.25 * 3.95) << "the paper's dense collapse in water";
    EXPECT_NEAR(dense.duration / loose.duration, 1.64, 0.3);
    // K3 = 0 (no dilatancy): loose and dense nearly alike, runouts within 30 % of each other.
    const CaseRun loose0 = run_case("water_loose_k3_0", "water_loose", 3.0, "--set soil.k3=0");
    const CaseRun dense0 = run_case("water_dense_k3_0", "water_dense", 3.0, "--set soil.k3=0");
    EXPECT_NEAR(dense0.runout / loose0.runout, 1.0, 0.3);
    // Quick against slow: one second after the release the loose front has run out at least twice as far,
    // relative to the dense one, as without dilatancy.
    EXPECT_GT(runout_at(loose, 1.0) / runout_at(dense, 1.0),
              2.0 * runout_at(loose0, 1.0) / runout_at(dense0, 1.0))
        << "the difference is dilatancy's";
    // Lower k, slower collapse.
    const CaseRun low_k =
        run_case("water_loose_k_low", "water_loose", 3.0, "--set fluid.hydraulic_conductivity=1e-4");
    EXPECT_LT(low_k.runout, loose.runout);
    // The loose grains compact (their packing rises towards phi_eq = 0.58: phi_l falls towards 0.42) and the
    // dense ones dilate, as fast as Darcy lets the pore water out or in: over the first second the compaction
    // per unit of k times the mean excess pore pressure at k = 1e-4 m/s is that at 5e-4 m/s to +-50 % (the
    // paper's "quickly reaches 0.42" cannot hold in a mixture that conserves the water's volume,
    // docs/validation.md, "Compaction is limited by drainage").
    EXPECT_GT(diag_at(loose, "soil_packing_median", 3.0), 0.55 + 0.004);
    EXPECT_LT(diag_at(dense, "soil_packing_median", 3.0), 0.60 - 0.004);
    const double c_loose = compaction_per_drainage(loose, 5e-4, 1.0);
    const double c_low_k = compaction_per_drainage(low_k, 1e-4, 1.0);
    std::cout << "compaction per (k p_excess) over 1 s: " << c_loose << " (k = 5e-4), " << c_low_k
              << " (k = 1e-4) 1/(m/s Pa)\n";
    EXPECT_GT(c_loose, 0.0);
    EXPECT_NEAR(c_low_k / c_loose, 1.0, 0.5);
}

TEST(TwoFluidValidation, GlycerineSolution) {
    const CaseRun water = run_case("water_loose_1s", "water_loose", 1.0);
    const CaseRun loose = run_case("glycerine_loose", "glycerine_loose", 1.0);
    const CaseRun dense = run_case("glycerine_dense", "glycerine_dense", 3.0);
    // At least 5x slower: the glycerine front after 1 s has gone at most a fifth as far as in water.
    EXPECT_LT(loose.runout, 0.2 * water.runout);
    // Only creeps: after 3 s the top has kept 90 % of its height and the front has moved less than 0.2 L0
    // (under 4 mm/s on average; water_dense: 0.51 L0 and 85 % at 3 s; the experiments: minutes).
    EXPECT_LT(dense.runout, 0.2) << "L0 in 3 s";
    EXPECT_GT(dense.diag.at("max_height").back(), 0.9 * 0.08) << "m after 3 s";
}
