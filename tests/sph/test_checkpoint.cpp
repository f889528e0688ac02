// A particle set through a checkpoint file: every field of the integrator's state comes back, and the
// density rate of files written before it was stored reads as zero.
#include "file_size_limit.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/sph/io/checkpoint.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>
#include <vector>

using namespace granval;
using namespace granval::sph;
namespace fs = std::filesystem;

namespace {
ParticleSet<2, double> three_particles() {
    ParticleSet<2, double> s;
    s.name = "water";
    for (int i = 0; i < 3; ++i) {
        s.add(Vec<2, double>{{0.1 * i, 0.2 * i}}, 1000.0 + i, 0.01 * (i + 1), 10 + i);
        s.v[0][i] = 1.0 + i;
        s.a[1][i] = -9.81 * i;
        s.drho[i] = 50.0 * (i - 1);
    }
    return s;
}

fs::path file_with(const ParticleSet<2, double>& s, const std::string& name) {
    const fs::path path = fs::temp_directory_path() / name;
    h5::Handle f = h5::create_file(path);
    detail::write_set(f, "set_water", s);
    return path;
}
} // namespace

TEST(Checkpoint, ASetComesBackWithItsDensityRate) {
    const ParticleSet<2, double> s = three_particles();
    const fs::path path = file_with(s, "granval_checkpoint_set.h5");
    h5::Handle f = h5::open_file(path);
    const ParticleSet<2, double> r = detail::read_set<2, double>(f, "set_water", "water");
    EXPECT_EQ(r.id, s.id);
    EXPECT_EQ(r.x[0], s.x[0]);
    EXPECT_EQ(r.v[0], s.v[0]);
    EXPECT_EQ(r.a[1], s.a[1]);
    EXPECT_EQ(r.rho, s.rho);
    EXPECT_EQ(r.m, s.m);
    EXPECT_EQ(r.drho, s.drho);
    fs::remove(path);
}

TEST(Checkpoint, AnOlderFileWithoutDensityRateReadsZeroAndAWrongLengthIsAnError) {
    const ParticleSet<2, double> s = three_particles();
    const fs::path path = file_with(s, "granval_checkpoint_old.h5");
    {
        h5::Handle f = h5::open_file(path, true);
        h5::Handle g = h5::open_group(f, "set_water");
        ASSERT_GE(H5Ldelete(g, "drho", H5P_DEFAULT), 0);
    }
    {
        h5::Handle f = h5::open_file(path);
        const ParticleSet<2, double> r = detail::read_set<2, double>(f, "set_water", "water");
        EXPECT_EQ(r.drho, std::vector<double>(3, 0.0));
        EXPECT_EQ(r.rho, s.rho);
    }
    {
        h5::Handle f = h5::open_file(path, true);
        h5::Handle g = h5::open_group(f, "set_water");
        h5::write_dataset(g, "drho", std::vector<double>{1.0, 2.0});
    }
    h5::Handle f = h5::open_file(path);
    try {
        (void)detail::read_set<2, double>(f, "set_water", "water");
        FAIL() << "a drho of 2 values for 3 particles was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("drho has 2 values, expected 3"), std::string::npos) << e.what();
    }
    fs::remove(path);
}

TEST(Checkpoint, AFailedWriteKeepsTheLastGoodCheckpoint) {
    const config::Config cfg =
        config::load(case_schema(), fs::path(GRANVAL_SOURCE_DIR) / "data" / "cases" / "dambreak.toml");
    const fs::path path =
        fs::temp_directory_path() / ("granval_checkpoint_keep_" + std::to_string(getpid()) + ".h5");
    CheckpointData<2, double> good;
    good.fluid = three_particles();
    good.steps = 7;
    good.time = 0.1;
    write_checkpoint(path, good, cfg);
    CheckpointData<2, double> big = good;
    big.steps = 8;
    for (int i = 0; i < 20000; ++i)
        big.fluid.add(Vec<2, double>{{1e-5 * i, 0.0}}, 1000.0, 0.01, 100 + i);
    std::string message;
    {
        const test::FileSizeLimit limit(64 * 1024);
        try {
            write_checkpoint(path, big, cfg);
        } catch (const Error& e) {
            message = e.what();
        }
    }
    EXPECT_NE(message.find("File too large"), std::string::npos) << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));
    const CheckpointData<2, double> back = read_checkpoint<2, double>(path, cfg);
    EXPECT_EQ(back.steps, 7) << "the checkpoint on disk is still the good one";
    EXPECT_EQ(back.fluid.size(), 3u);
    fs::remove(path);
}
