// `granval simulate` on the dry granular collapse: the a = 1.33 column (dry_loose.toml) at coarse resolution,
// runout and final height inside the bands of docs/validation.md ("## Dry granular collapse"), the collapse
// duration written to run.json, and bad soil input refused by key.
#include "cli_helpers.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/profile_series.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace granval::test;
namespace fs = std::filesystem;

namespace {
std::string text_of(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
} // namespace

TEST(DryCollapse, CoarseColumnA133RunsOutInsideTheBand) {
    // dx = 5 mm (12 x 16 particles), E = 15 MPa (a tenth of Table I, so the elastic time step is 3.2x longer;
    // docs/validation.md gives the E = 150 MPa figures too), to t = 0.8 s: 50 s on a busy core.
    const fs::path out = fresh_dir("dry_a133");
    const Result r =
        run("simulate " + source("data/cases/dry_loose.toml") + " --out " + out.string() +
            " --dx 0.005 --quiet --set output.particles=false --set soil.youngs_modulus=15e6"
            " --set time.end=0.8 --set output.interval=0.02 --set output.front_thickness=0.0075");
    ASSERT_EQ(r.code, 0) << r.output;
    const granval::ProfileSeries p = granval::read_profile_series(out / "profiles.h5");
    const double L0 = 0.06;
    EXPECT_NEAR(p.gate_x, L0, 1e-12);
    EXPECT_NEAR(p.h_at(0, 0), 0.08, 1e-9) << "initial column top";
    const std::size_t last = p.t.size() - 1;
    const double runout = (p.front.back() - L0) / L0;
    double hmax = 0.0;
    for (std::size_t k = 0; k < p.x.size(); ++k) hmax = std::max(hmax, p.h_at(last, k));
    std::cout << "dry a = 1.33, dx = 5 mm: (L_inf - L0)/L0 = " << runout << ", H_inf/L0 = " << hmax / L0 << "\n";
    RecordProperty("runout", std::to_string(runout));
    RecordProperty("final_height", std::to_string(hmax / L0));
    // Band: the published laws at a = 1.33 span 1.2 a = 1.60 (Lube) to 1.8 a = 2.40 (Lajeunesse); widened by
    // 15 % that is [1.36, 2.76]. Recorded for this run (docs/validation.md): 2.01, H_inf/L0 = 0.93, 0.36 s.
    EXPECT_GE(runout, 1.36);
    EXPECT_LE(runout, 2.76);
    EXPECT_GT(hmax / L0, 0.7);
    EXPECT_LT(hmax / L0, 1.33);
    const std::string js = text_of(out / "run.json");
    EXPECT_NE(js.find("\"phase\": \"soil\""), std::string::npos);
    // The deposit's edge at 7.5 mm (run.json, output.front_thickness): the library's reading of profiles.h5,
    // inside the deposit, behind the contract's front (h of one particle).
    const std::string key = "\"runout_at_thickness\": ";
    const auto at = js.find(key);
    ASSERT_NE(at, std::string::npos) << js;
    const double thick = std::stod(js.substr(at + key.size()));
    const double edge = granval::front_at_thickness(p, last, 0.0075, 0.01);
    EXPECT_NEAR(thick, (edge - L0) / L0, 1e-6);
    EXPECT_GT(thick, 0.5);
    EXPECT_LE(thick, runout + 1e-9);
    const double duration = granval::collapse_duration(p).duration;
    EXPECT_TRUE(std::isfinite(duration));
    EXPECT_NEAR(duration, 0.48, 0.25 * 0.48) << "the paper's loose dry collapse is over within 0.48 s";
    const auto diag = read_csv(out / "diagnostics.csv");
    EXPECT_EQ(diag.count("profile_change"), 1u);
}

TEST(DryCollapse, WideKernelSurvivesTheThinningSurface) {
    // h = 2 dx at dx = 2.5 mm, to 0.3 s (35 s): the column's top-left corner thins out as it leaves the wall;
    // without the density floor (kSoilDensityFloor, soil_solver.hpp) its density fell to 8 % of rho_0, its
    // volume outweighed its neighbours' and the run blew up at t = 0.267 s (docs/validation.md).
    const fs::path out = fresh_dir("dry_wide_kernel");
    const Result r = run("simulate " + source("data/cases/dry_loose.toml") + " --out " + out.string() +
                         " --dx 0.0025 --quiet --set output.particles=false --set soil.youngs_modulus=15e6"
                         " --set sph.smoothing_ratio=2.0 --set sph.wall_layers=5 --set time.end=0.3"
                         " --set output.interval=0.02");
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string js = text_of(out / "run.json");
    EXPECT_NE(js.find("\"status\": \"complete\""), std::string::npos) << js;
    const auto diag = read_csv(out / "diagnostics.csv");
    const auto& v = diag.at("max_speed");
    EXPECT_LT(*std::max_element(v.begin(), v.end()), 1.5)
        << "m/s: a collapse of 8 cm, no particle thrown out";
}

TEST(DryCollapse, BadSoilInputFailsNamingTheKey) {
    const fs::path out = fresh_dir("dry_bad");
    const std::string c = "simulate " + source("data/cases/dry_loose.toml") + " --out " + out.string() + " --quiet ";
    for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
             {"--set soil.friction_angle=95", "soil.friction_angle"},
             {"--set soil.poisson_ratio=0.6", "soil.poisson_ratio"},
             {"--set soil.youngs_modulus=0", "soil.youngs_modulus"},
             {"--set soil.column_length=0.5", "soil.column_length"}}) {
        const Result r = run(c + set);
        EXPECT_NE(r.code, 0) << set;
        EXPECT_NE(r.output.find(key), std::string::npos) << set << ": " << r.output;
    }
}
