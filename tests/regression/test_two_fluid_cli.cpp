// `granval simulate` on the submerged collapse (two_fluid_solver.hpp): the paper's water cases at a coarse
// resolution for 0.3 s, asserting the sign of the excess pore pressure inside the column that the paper
// reports (Wang et al. 2017 Figs. 11 and 15: positive for the loose packing, which compacts; negative for the
// dense one, which dilates), the direction in which the water fraction moves, and the run's outputs.
#include "cli_helpers.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numeric>

using namespace granval::test;
namespace fs = std::filesystem;

namespace {
struct PorePressureRun {
    double mean_excess = 0;      ///< Pa, time average over the outputs after t = 0 of the column mean
    double fluid_fraction_0 = 0; ///< -, mean phi_l inside the column at t = 0
    double fluid_fraction_end = 0;
    double packing_0 = 0, packing_end = 0; ///< -, median packing rho_k / rho~_s of the soil particles
    std::map<std::string, std::vector<double>> diagnostics;
};

PorePressureRun run_case(const std::string& name) {
    // dx = 5 mm (12 x 16 soil, 48 x 20 water particles), Table I's E = 150 MPa as the case files give it
    // (the automatic pore-water c0 no longer follows E: 120 / 133 m/s), one thread: about 70 s each on a
    // quiet core. Measured: column mean +103 Pa loose and -88 Pa dense over the outputs of 0-0.3 s.
    const fs::path out = fresh_dir("two_fluid_" + name);
    const Result r =
        run("simulate " + source("data/cases/" + name + ".toml") + " --out " + out.string() +
            " --dx 0.005 --end-time 0.3 --quiet --set output.particles=false --set output.interval=0.01"
            " --set sph.threads=1");
    EXPECT_EQ(r.code, 0) << r.output;
    PorePressureRun p;
    p.diagnostics = read_csv(out / "diagnostics.csv");
    const auto& pe = p.diagnostics["excess_pore_pressure_mean"];
    const auto& phi = p.diagnostics["water_fraction_mean"];
    if (pe.size() < 2 || phi.size() < 2) {
        ADD_FAILURE() << "diagnostics.csv of " << name << " lacks the pore-pressure columns";
        return p;
    }
    p.mean_excess = std::accumulate(pe.begin() + 1, pe.end(), 0.0) / static_cast<double>(pe.size() - 1);
    p.fluid_fraction_0 = phi.front();
    p.fluid_fraction_end = phi.back();
    const auto& packing = p.diagnostics["soil_packing_median"];
    if (packing.size() < 2) {
        ADD_FAILURE() << "diagnostics.csv of " << name << " lacks soil_packing_median";
        return p;
    }
    p.packing_0 = packing.front();
    p.packing_end = packing.back();
    const std::string js = read_text(out / "run.json");
    EXPECT_NE(js.find("\"status\": \"complete\""), std::string::npos) << js;
    EXPECT_NE(js.find("\"submerged\": true"), std::string::npos) << js;
    // Each phase's own count (a 6 x 8 cm column and 0.24 x 0.10 m of water at dx = 5 mm); soil_particles once
    // counted the water too.
    EXPECT_NE(js.find("\"soil_particles\": 192,"), std::string::npos) << js;
    EXPECT_NE(js.find("\"water_particles\": 960,"), std::string::npos) << js;
    const auto probes = read_csv(out / "probes.csv");
    EXPECT_EQ(probes.count("excess_pore_pressure_0"), 1u);
    EXPECT_EQ(probes.at("t").size(), pe.size());
    return p;
}
} // namespace

TEST(TwoFluidCollapse, LooseCompactsWithPositiveAndDenseDilatesWithNegativeExcessPorePressure) {
    const PorePressureRun loose = run_case("water_loose");
    const PorePressureRun dense = run_case("water_dense");
    std::cout << "0-0.3 s mean excess pore pressure in the column: loose " << loose.mean_excess
              << " Pa, dense " << dense.mean_excess << " Pa; phi_l loose " << loose.fluid_fraction_0 << " -> "
              << loose.fluid_fraction_end << ", dense " << dense.fluid_fraction_0 << " -> "
              << dense.fluid_fraction_end << "; median packing loose " << loose.packing_0 << " -> "
              << loose.packing_end << ", dense " << dense.packing_0 << " -> " << dense.packing_end << "\n";
    RecordProperty("loose_mean_excess", std::to_string(loose.mean_excess));
    RecordProperty("dense_mean_excess", std::to_string(dense.mean_excess));
    EXPECT_GT(loose.mean_excess, 0.0) << "Pa: the loose packing compacts and expels its water";
    EXPECT_LT(dense.mean_excess, 0.0) << "Pa: the dense packing dilates and draws water in";
    // The bulk's pore water: phi_l = 1 - packing falls in the loose column and rises in the dense one, as
    // fast as the water can drain (docs/validation.md). The column mean of phi_l over the water inside the
    // mass also counts the spreading column's thinned edges: in the dense one it still rises, in the loose
    // one (packing-driven psi) it rose by 8e-4 in 0.3 s while the bulk compacted, so it is not the bulk's
    // measure.
    EXPECT_GT(loose.packing_end, loose.packing_0) << "the loose bulk compacts: phi_l falls towards 0.42";
    EXPECT_LT(dense.packing_end, dense.packing_0) << "the dense bulk dilates: phi_l rises towards 0.42";
    EXPECT_GT(dense.fluid_fraction_end, dense.fluid_fraction_0) << "phi_l rises towards 1 - phi_eq = 0.42";
    // The dense column is held by its negative pore pressure: it moves far less than the loose one.
    const double loose_front = loose.diagnostics.at("front_x").back(),
                 dense_front = dense.diagnostics.at("front_x").back();
    EXPECT_GT(loose_front - 0.06, 2.0 * (dense_front - 0.06)) << "m of runout after 0.3 s";
}

TEST(TwoFluidCollapse, BadSubmergedInputFailsNamingTheKey) {
    const fs::path out = fresh_dir("two_fluid_bad");
    const std::string c =
        "simulate " + source("data/cases/water_loose.toml") + " --out " + out.string() + " --quiet ";
    for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
             {"--set water.level=0.05", "water.level"},
             {"--set fluid.hydraulic_conductivity=-1e-4", "fluid.hydraulic_conductivity"},
             {"--set soil.initial_solid_fraction=1.1", "soil.initial_solid_fraction"},
             {"--set soil.equilibrium_solid_fraction=1.5", "soil.equilibrium_solid_fraction"}}) {
        const Result r = run(c + set);
        EXPECT_NE(r.code, 0) << set;
        EXPECT_NE(r.output.find(key), std::string::npos) << set << ": " << r.output;
        EXPECT_FALSE(fs::exists(out / "run.json")) << set << ": no output that looks complete";
    }
}

TEST(TwoFluidCollapse, InterruptedRunResumesToTheSameResult) {
    // Covers the soil's checkpoint too (SoilSolver::save/restore: stress, plastic strain, solid fraction,
    // gate), and at Table I's E the soil's sub-steps (3 per water step here, docs/models.md).
    const std::string args =
        "simulate " + source("data/cases/water_loose.toml") +
        " --dx 0.005 --end-time 0.08 --quiet --set output.particles=false --set output.interval=0.01"
        " --set sph.threads=1";
    const fs::path whole = fresh_dir("two_fluid_whole"), cut = fresh_dir("two_fluid_cut");
    ASSERT_EQ(run(args + " --out " + whole.string()).code, 0);
    auto count = [](const std::string& js, const std::string& key) {
        const auto at = js.find("\"" + key + "\": ");
        return at == std::string::npos ? -1L : std::stol(js.substr(at + key.size() + 4));
    };
    const std::string whole_json = read_text(whole / "run.json");
    EXPECT_EQ(count(whole_json, "soil_substeps"), 0) << whole_json;
    EXPECT_GE(count(whole_json, "soil_steps"), 2 * count(whole_json, "steps"))
        << "at Table I's E the soil sub-steps: " << whole_json;
    const int code = run_and_interrupt(args + " --out " + cut.string(), cut / "case.resolved.toml", 2.0);
    if (code == 0) GTEST_SKIP() << "the run finished before the signal; nothing to resume";
    ASSERT_EQ(code, 130);
    ASSERT_TRUE(fs::exists(cut / "checkpoint.h5"));
    EXPECT_NE(read_text(cut / "run.json").find("interrupted"), std::string::npos);
    const Result resumed = run(args + " --resume --out " + cut.string());
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_FALSE(fs::exists(cut / "checkpoint.h5"));
    const auto a = read_csv(whole / "diagnostics.csv"), b = read_csv(cut / "diagnostics.csv");
    ASSERT_EQ(a.at("t").size(), b.at("t").size());
    for (std::size_t i = 0; i < a.at("t").size(); ++i) {
        EXPECT_NEAR(a.at("front_x")[i], b.at("front_x")[i], 1e-9) << i;
        EXPECT_NEAR(a.at("kinetic_energy")[i], b.at("kinetic_energy")[i],
                    1e-6 * a.at("kinetic_energy")[i] + 1e-15)
            << i;
        EXPECT_NEAR(a.at("excess_pore_pressure_mean")[i], b.at("excess_pore_pressure_mean")[i], 1e-3) << i;
    }
    EXPECT_EQ(count(read_text(cut / "run.json"), "soil_steps"), count(whole_json, "soil_steps"))
        << "the resumed run took the same soil sub-steps";
}
