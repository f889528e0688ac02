#include "granval/core/error.hpp"
#include "granval/sph/io/case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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

TEST(Case, ContradictionsAreNamed) {
    EXPECT_NE(error_of(kDamBreak, {"water.column_length=0.6"}).find("does not fit the tank"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"water.column_height=0.3"}).find("above the walls"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"water.column_length=0"}).find("give both"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.dx=0.5"}).find("no water particle"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.dx=1e-6"}).find("above the limit of 5e7"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"sph.wall_layers=2"}).find("do not cover the kernel support"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"time.end=0"}).find("'time.end'"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"time.end=-1"}).find("out of range"), std::string::npos);
    EXPECT_NE(error_of(kDamBreak, {"output.probes=[[0.7, 0.1]]"}).find("outside the tank"), std::string::npos);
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
