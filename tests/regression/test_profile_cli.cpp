// `granval profile` on granval's own particles: a tiny dry column simulated, its soil snapshots exported from
// particles.h5 as CSV (one file per snapshot, time from the file name) and as VTP (binary, one file with a
// TimeValue each), converted, and compared with the run's own profiles.h5 (docs/formats.md, "granval
// profile"); and bad input refused with the file named and nothing written.
#include "cli_helpers.hpp"
#include "granval/core/h5.hpp"
#include "granval/core/profile_series.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <gtest/gtest.h>

using namespace granval::test;
namespace fs = std::filesystem;

namespace {

struct Snapshot {
    double time;
    std::vector<double> pos; ///< [N, 3]
};

std::vector<Snapshot> soil_snapshots(const fs::path& particles) {
    namespace h5 = granval::h5;
    h5::Handle f = h5::open_file(particles);
    h5::Handle snaps = h5::open_group(f, "snapshots");
    std::vector<Snapshot> out;
    for (const std::string& name : h5::children(snaps)) {
        h5::Handle g = h5::open_group(snaps, name);
        h5::Handle soil = h5::open_group(g, "soil");
        out.push_back(
            {h5::read_attribute_double(g, "time").value(), h5::read_dataset<double>(soil, "position")});
    }
    return out;
}

std::string base64(const std::vector<unsigned char>& b) {
    const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < b.size(); i += 3) {
        const unsigned v = (unsigned{b[i]} << 16) | (i + 1 < b.size() ? unsigned{b[i + 1]} << 8 : 0u) |
                           (i + 2 < b.size() ? unsigned{b[i + 2]} : 0u);
        out += abc[(v >> 18) & 63u];
        out += abc[(v >> 12) & 63u];
        out += i + 1 < b.size() ? abc[(v >> 6) & 63u] : '=';
        out += i + 2 < b.size() ? abc[v & 63u] : '=';
    }
    return out;
}

void write_vtp(const fs::path& p, const Snapshot& s) {
    std::vector<unsigned char> block(8 + s.pos.size() * sizeof(double));
    const std::uint64_t n = s.pos.size() * sizeof(double);
    std::memcpy(block.data(), &n, 8);
    std::memcpy(block.data() + 8, s.pos.data(), n);
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", s.time);
    std::ofstream(p)
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n<PolyData>\n<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" "
           "NumberOfTuples=\"1\" format=\"ascii\">"
        << t << "</DataArray></FieldData>\n<Piece NumberOfPoints=\"" << s.pos.size() / 3
        << "\" NumberOfVerts=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
           "format=\"binary\">"
        << base64(block) << "</DataArray></Points>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

void expect_same_series(const granval::ProfileSeries& got, const granval::ProfileSeries& want,
                        const char* what) {
    ASSERT_EQ(got.nt(), want.nt()) << what;
    ASSERT_EQ(got.nx(), want.nx()) << what;
    for (std::size_t i = 0; i < want.nx(); ++i)
        EXPECT_NEAR(got.x[i], want.x[i], 1e-15) << what;
    double worst = 0.0;
    for (std::size_t it = 0; it < want.nt(); ++it) {
        EXPECT_NEAR(got.t[it], want.t[it], 1e-15 * std::max(1.0, want.t[it])) << what;
        EXPECT_NEAR(got.front[it], want.front[it], 1e-15) << what << " front at " << it;
        for (std::size_t k = 0; k < want.nx(); ++k)
            worst = std::max(worst, std::abs(got.h_at(it, k) - want.h_at(it, k)));
    }
    EXPECT_LE(worst, 1e-15) << what << ": largest |h difference| " << worst << " m";
    EXPECT_NEAR(got.gate_x, want.gate_x, 1e-15) << what;
}

} // namespace

TEST(ProfileCli, GranvalsOwnParticlesGiveItsOwnProfiles) {
    const fs::path out = fresh_dir("profile_roundtrip");
    Result r = run(
        "simulate " + source("data/cases/dry_loose.toml") + " --out " + (out / "run").string() +
        " --dx 0.01 --quiet --set soil.youngs_modulus=15e6 --set time.end=0.1 --set output.interval=0.02");
    ASSERT_EQ(r.code, 0) << r.output;
    const granval::ProfileSeries own = granval::read_profile_series(out / "run" / "profiles.h5");
    const auto snaps = soil_snapshots(out / "run" / "particles.h5");
    ASSERT_EQ(snaps.size(), own.nt());
    ASSERT_GE(snaps.size(), 5u);
    // CSV, one file per snapshot, 17 significant digits; the time from the file name (microseconds).
    std::string csv_files, vtp_files;
    for (std::size_t k = 0; k < snaps.size(); ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "soil_%07lld.csv",
                      static_cast<long long>(std::llround(snaps[k].time * 1e6)));
        std::ofstream f(out / name);
        f << "x,y,z\n";
        char line[128];
        for (std::size_t i = 0; i + 2 < snaps[k].pos.size(); i += 3) {
            std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", snaps[k].pos[i], snaps[k].pos[i + 1],
                          snaps[k].pos[i + 2]);
            f << line;
        }
        csv_files += " " + (out / name).string();
        const fs::path vtp = out / ("soil_" + std::to_string(k) + ".vtp");
        write_vtp(vtp, snaps[k]);
        vtp_files += " " + vtp.string();
    }
    const std::string common =
        " --dx 0.01 --gate-x 0.06 --length 0.3 --column-height 0.08 --column-length 0.06";
    r = run("profile" + csv_files + common + " --time-from-name 1e-6 --out " + (out / "csv.h5").string());
    ASSERT_EQ(r.code, 0) << r.output;
    // The file-name times are rounded to a microsecond: compare the shapes at the run's own times.
    granval::ProfileSeries from_csv = granval::read_profile_series(out / "csv.h5");
    for (std::size_t k = 0; k < own.nt(); ++k)
        EXPECT_NEAR(from_csv.t[k], own.t[k], 1e-6);
    from_csv.t = own.t;
    expect_same_series(from_csv, own, "CSV");
    r = run("profile" + vtp_files + common + " --out " + (out / "vtp.h5").string());
    ASSERT_EQ(r.code, 0) << r.output;
    expect_same_series(granval::read_profile_series(out / "vtp.h5"), own, "VTP");
    // Snapshots out of time order: refused, the file named, no series written.
    const std::string reversed = " " + (out / "soil_1.vtp").string() + " " + (out / "soil_0.vtp").string();
    r = run("profile" + reversed + common + " --out " + (out / "bad.h5").string());
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("increasing time order"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("soil_0.vtp"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out / "bad.h5"));
}

TEST(ProfileCli, BadParticleFilesAreRefusedByName) {
    const fs::path out = fresh_dir("profile_bad");
    fs::create_directories(out);
    auto refuse = [&](const std::string& name, const std::string& text, const std::string& extra,
                      const std::string& expect) {
        std::ofstream(out / name) << text;
        const Result r = run("profile " + (out / name).string() + " --dx 0.005 --gate-x 0.06" + extra +
                             " --out " + (out / "p.h5").string());
        EXPECT_NE(r.code, 0) << name;
        EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(expect), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(out / "p.h5")) << name;
    };
    refuse("a.xyz", "x,y\n0,0\n", "", "unknown format");
    refuse("b.csv", "x,y\n0.01,0.01\n", "", "no time");
    refuse("c.csv", "t,x,y\n0,0.01,inf\n", "", "coordinates must be finite");
    refuse("d.dat", "VARIABLES=\"X\",\"Y\",\"zone\"\nZONE T=\"time 0\" I=1 F=POINT\n0.01 0.01 1\n",
           " --select zone=2", "no particles");
}
