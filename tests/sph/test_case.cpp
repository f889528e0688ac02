#include "granval/core/error.hpp"
#include "granval/sph/io/case.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace granval;
namespace fs = std::filesystem;

namespace {
const char* kDamBreak = R"(
[tank]
length = 0.5
height = 0.2
[water]
column_length = 0.1
column_height = 0.2
[sph]
dx = 0.005
[time]
end = 0.1
)";

std::string error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
    try {
        sph::resolve_case(config::parse(sph::case_schema(), toml, "case.toml", sets));
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST(Case, EveryBundledCaseLoadsAndResolves) {
    std::size_t n = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(GRANVAL_SOURCE_DIR) / "data" / "cases")) {
        if (entry.path().extension() != ".toml") continue;
        const config::Config c = config::load(sph::case_schema(), entry.path());
        EXPECT_NO_THROW(sph::resolve_case(c)) << entry.path();
        ++n;
    }
    EXPECT_GE(n, 2u);
}

TEST(Case, ResolvesGeometryAndAutomaticSoundSpeed) {
    const sph::CaseSpec s = sph::resolve_case(config::parse(sph::case_schema(), kDamBreak, "c"));
    ASSERT_EQ(s.water.size(), 1u);
    EXPECT_DOUBLE_EQ(s.gate_x, 0.1);
    EXPECT_EQ(s.estimated_particles, 20u * 40u);
    EXPECT_NEAR(s.sound_speed, 10.0 * std::sqrt(2.0 * 9.81 * 0.2), 1e-12);
    EXPECT_DOUBLE_EQ(s.profile_dx, 0.005);
}

TEST(Case, OptionNamesBecomeTheirTypesAndUnknownNamesAreRefusedNamingTheKey) {
    const auto resolve = [](const std::vector<std::string>& sets) {
        return sph::resolve_case(config::parse(sph::case_schema(), kDamBreak, "c", sets));
    };
    const sph::CaseSpec d = resolve({});
    EXPECT_EQ(d.kernel, sph::KernelKind::wendland_c2);
    EXPECT_EQ(d.precision, sph::Precision::float64);
    EXPECT_EQ(d.wall_condition, sph::WallCondition::NoSlip);
    const sph::CaseSpec s =
        resolve({"sph.kernel=cubic_spline", "sph.precision=float", "sph.wall_condition=free_slip",
                 "gate.removal=lifted", "gate.wall_condition=no_slip", "soil.plastic_potential=eq3",
                 "soil.dilatancy_model=critical_state", "soil.dilatancy_fraction=packing"});
    EXPECT_EQ(s.kernel, sph::KernelKind::cubic_spline);
    EXPECT_STREQ(sph::name(s.kernel), "cubic_spline");
    EXPECT_EQ(s.precision, sph::Precision::float32);
    EXPECT_STREQ(sph::name(s.precision), "float");
    EXPECT_EQ(s.wall_condition, sph::WallCondition::FreeSlip);
    EXPECT_EQ(s.gate.removal, sph::GateRemoval::lifted);
    EXPECT_EQ(s.gate.wall_condition, sph::GateWallCondition::no_slip);
    EXPECT_EQ(s.soil.plastic_potential, sph::PlasticPotential::eq3);
    EXPECT_EQ(s.soil.dilatancy_model, sph::DilatancyModel::critical_state);
    EXPECT_EQ(s.soil.dilatancy_fraction, sph::DilatancyFraction::packing);
    for (const std::string key : {"soil.plastic_potential", "gate.removal", "sph.precision"}) {
        const std::string msg = error_of(kDamBreak, {key + "=bui"});
        EXPECT_NE(msg.find(key), std::string::npos) << msg;
        EXPECT_NE(msg.find("bui"), std::string::npos) << msg;
    }
}

TEST(Case, ContradictionsAreNamed) {
    EXPECT_NE(error_of(kDamBreak, {"water.column_length=0.6"}).find("does not fit the tank"),
              std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"water.column_height=0.3"}).find("above the walls"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"water.column_length=0"}).find("give both"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.dx=0.5"}).find("no water particle"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.dx=1e-6"}).find("above the limit of 5e7"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.wall_layers=2"}).find("do not cover the kernel support"),
              std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"time.end=0"}).find("'time.end'"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"time.end=-1"}).find("out of range"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"output.probes=[[0.7, 0.1]]"}).find("outside the tank"),
              std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.kernel=gaussian"}).find("wendland_c2"), std::string::npos);
    EXPECT_NE(error_of("[tank]\nlength = 1.0\n"), "");
}

TEST(Case, DocumentationListsEveryKeyAsTheProgramPrintsIt) {
    std::ifstream in(fs::path(GRANVAL_SOURCE_DIR) / "docs" / "cases.md");
    ASSERT_TRUE(in) << "docs/cases.md is missing: regenerate it with `granval cases > docs/cases.md`";
    std::stringstream buf;
    buf << in.rdbuf();
    EXPECT_NE(buf.str().find(sph::case_schema().markdown()), std::string::npos)
        << "docs/cases.md is out of date: regenerate it with `granval cases > docs/cases.md`";
}

TEST(Case, NonFiniteAndAbsurdValuesAreRefusedByKey) {
    // Each names its key; none reaches the solver.
    for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
             {"time.end=inf", "time.end"},
             {"tank.length=inf", "tank.length"},
             {"soil.youngs_modulus=inf", "soil.youngs_modulus"},
             {"soil.youngs_modulus=1e300", "soil.youngs_modulus"},
             {"soil.poisson_ratio=0.4999999", "soil.poisson_ratio"},
             {"soil.density=1e-12", "soil.density"},
             {"fluid.density=1e-12", "fluid.density"},
             {"fluid.sound_speed=1e9", "fluid.sound_speed"},
             {"output.interval=inf", "output.interval"},
             {"output.profile_dx=1e-8", "output.profile_dx"},
             {"sph.dx=0", "sph.dx"},
             {"time.end=0", "time.end"}}) {
        const std::string msg = error_of(kDamBreak, {set});
        EXPECT_NE(msg.find(key), std::string::npos) << set << ": " << msg;
    }
    EXPECT_EQ(error_of(kDamBreak, {"soil.poisson_ratio=0.49", "output.profile_dx=0.001"}), "");
}

TEST(Case, TheRunEstimateRefusesRunsBeyondTheLimitsNamingTheKey) {
    auto limit_error = [](const std::vector<std::string>& sets) {
        try {
            const sph::CaseSpec spec =
                sph::resolve_case(config::parse(sph::case_schema(), kDamBreak, "case.toml", sets));
            sph::check_run_limits(sph::estimate_run(spec), spec, "case.toml");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(limit_error({}), "");
    const std::string outputs = limit_error({"output.interval=1e-12"});
    EXPECT_NE(outputs.find("output.interval"), std::string::npos) << outputs;
    EXPECT_NE(outputs.find("--force"), std::string::npos) << outputs;
    const std::string steps = limit_error({"time.end=1e7"});
    EXPECT_NE(steps.find("particle-steps"), std::string::npos) << steps;
    EXPECT_NE(steps.find("fluid.sound_speed"), std::string::npos) << steps;
    // The estimate of the dam break: c0 = 10 sqrt(2 g 0.2) = 19.8 m/s, h = 2 dx, dt = 0.25 h / c0.
    const sph::CaseSpec spec = sph::resolve_case(config::parse(sph::case_schema(), kDamBreak, "case.toml"));
    const sph::RunEstimate e = sph::estimate_run(spec);
    EXPECT_NEAR(e.water_dt, 0.25 * 0.01 / spec.sound_speed, 1e-12);
    EXPECT_NEAR(e.steps, 0.1 / e.water_dt, 1e-6 * e.steps);
    EXPECT_DOUBLE_EQ(e.outputs, 11.0); // t = 0, 0.01, ..., 0.1
    EXPECT_DOUBLE_EQ(sph::estimate_run(sph::resolve_case(config::parse(sph::case_schema(), kDamBreak,
                                                                       "case.toml", {"time.end=0.105"})))
                         .outputs,
                     12.0); // and the end time
}
