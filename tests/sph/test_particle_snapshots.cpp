// Readers of other codes' particle files and their conversion to a profile series (granval profile).
#include "granval/core/error.hpp"
#include "granval/sph/io/particle_snapshots.hpp"
#include "granval/sph/operators/surface_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace granval::sph::io;

namespace {

fs::path write_file(const std::string& name, const std::string& text) {
    const fs::path dir = fs::temp_directory_path() / "granval_test_particle_snapshots";
    fs::create_directories(dir);
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

std::string base64(const std::vector<unsigned char>& b) {
    const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < b.size(); i += 3) {
        const unsigned v = (unsigned{b[i]} << 16) | (unsigned{b[i + 1]} << 8) | b[i + 2];
        for (int k = 3; k >= 0; --k)
            out += abc[(v >> (6 * k)) & 63u];
    }
    if (i + 1 == b.size()) {
        const unsigned v = unsigned{b[i]} << 16;
        out += abc[(v >> 18) & 63u];
        out += abc[(v >> 12) & 63u];
        out += "==";
    } else if (i + 2 == b.size()) {
        const unsigned v = (unsigned{b[i]} << 16) | (unsigned{b[i + 1]} << 8);
        out += abc[(v >> 18) & 63u];
        out += abc[(v >> 12) & 63u];
        out += abc[(v >> 6) & 63u];
        out += '=';
    }
    return out;
}

template <class T>
std::vector<unsigned char> bytes_of(const std::vector<T>& v) {
    std::vector<unsigned char> b(v.size() * sizeof(T));
    std::memcpy(b.data(), v.data(), b.size());
    return b;
}

template <class H>
std::vector<unsigned char> with_header(const std::vector<unsigned char>& data) {
    const H n = static_cast<H>(data.size());
    std::vector<unsigned char> b(sizeof(H) + data.size());
    std::memcpy(b.data(), &n, sizeof(H));
    std::copy(data.begin(), data.end(), b.begin() + static_cast<std::ptrdiff_t>(sizeof(H)));
    return b;
}

// Three particles, the middle one tagged 2 (the selection tests keep it alone).
const std::vector<double> kX = {0.0025, 0.0075, 0.0125}, kY = {0.0025, 0.0075, 0.0025};

} // namespace

TEST(ParticleSnapshots, CsvWithATimeColumnGivesOneSnapshotPerTime) {
    const auto p = write_file("two.csv", "# comment\nt,x,y,z\n0,0.0025,0.0025,0\n0,0.0075,0.0075,0\n"
                                         "0.5,0.0125,0.0025,0\n");
    const auto s = read_particle_snapshots(p, {});
    ASSERT_EQ(s.size(), 2u);
    EXPECT_DOUBLE_EQ(s[0].time, 0.0);
    EXPECT_EQ(s[0].x, (std::vector<double>{0.0025, 0.0075}));
    EXPECT_EQ(s[0].y, (std::vector<double>{0.0025, 0.0075}));
    EXPECT_DOUBLE_EQ(s[1].time, 0.5);
    EXPECT_EQ(s[1].x, (std::vector<double>{0.0125}));
}

TEST(ParticleSnapshots, CsvWithoutTimeTakesTheOptionOrTheFileName) {
    const auto p = write_file("part_0150.csv", "\"Points:0\",\"Points:1\",\"Points:2\"\n0.1,0.2,0\n");
    SnapshotReadOptions o;
    o.time = 0.25;
    EXPECT_DOUBLE_EQ(read_particle_snapshots(p, o)[0].time, 0.25);
    SnapshotReadOptions byname;
    byname.name_time_scale = 0.01;
    const auto s = read_particle_snapshots(p, byname);
    EXPECT_DOUBLE_EQ(s[0].time, 1.5);
    EXPECT_DOUBLE_EQ(s[0].x[0], 0.1);
    EXPECT_DOUBLE_EQ(s[0].y[0], 0.2);
}

TEST(ParticleSnapshots, VtpAsciiWithTimeValueAndSelection) {
    const auto p = write_file("ascii.vtp", R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
 <PolyData>
  <FieldData><DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">0.75</DataArray></FieldData>
  <Piece NumberOfPoints="3" NumberOfVerts="0">
   <Points><DataArray type="Float32" NumberOfComponents="3" Format="ascii">
     0.0025 0.0025 0  0.0075 0.0075 0  0.0125 0.0025 0
   </DataArray></Points>
   <PointData><DataArray type="Int32" Name="Material" format="ascii">1 2 1</DataArray></PointData>
  </Piece>
 </PolyData>
</VTKFile>
)");
    SnapshotReadOptions o;
    o.select.push_back(parse_field_selection("material=2"));
    const auto s = read_particle_snapshots(p, o);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_DOUBLE_EQ(s[0].time, 0.75);
    ASSERT_EQ(s[0].x.size(), 1u);
    EXPECT_FLOAT_EQ(static_cast<float>(s[0].x[0]), 0.0075f);
    EXPECT_FLOAT_EQ(static_cast<float>(s[0].y[0]), 0.0075f);
}

TEST(ParticleSnapshots, VtpInlineBase64AsOneStreamAndAsHeaderThenData) {
    std::vector<float> pos;
    for (std::size_t i = 0; i < 3; ++i)
        pos.insert(pos.end(), {static_cast<float>(kX[i]), static_cast<float>(kY[i]), 0.f});
    const std::string one = base64(with_header<std::uint32_t>(bytes_of(pos)));
    const auto data = bytes_of(pos);
    const std::uint32_t n = static_cast<std::uint32_t>(data.size());
    std::vector<unsigned char> head(4);
    std::memcpy(head.data(), &n, 4);
    const std::string two = base64(head) + base64(data);
    for (const std::string& enc : {one, two}) {
        const auto p = write_file(
            "bin.vtp", "<VTKFile type=\"PolyData\" byte_order=\"LittleEndian\" header_type=\"UInt32\">"
                       "<PolyData><Piece NumberOfPoints=\"3\"><Points>"
                       "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"binary\">" +
                           enc + "</DataArray></Points></Piece></PolyData></VTKFile>");
        SnapshotReadOptions o;
        o.time = 1.0;
        const auto s = read_particle_snapshots(p, o);
        ASSERT_EQ(s[0].x.size(), 3u);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_EQ(s[0].x[i], static_cast<double>(static_cast<float>(kX[i])));
            EXPECT_EQ(s[0].y[i], static_cast<double>(static_cast<float>(kY[i])));
        }
    }
}

TEST(ParticleSnapshots, VtpAppendedRawWithUInt64Headers) {
    std::vector<double> pos;
    for (std::size_t i = 0; i < 3; ++i)
        pos.insert(pos.end(), {kX[i], kY[i], 0.0});
    const auto block_pos = with_header<std::uint64_t>(bytes_of(pos));
    const auto block_tag = with_header<std::uint64_t>(bytes_of(std::vector<std::int32_t>{1, 2, 1}));
    std::string raw(block_pos.begin(), block_pos.end());
    raw.append(block_tag.begin(), block_tag.end());
    const auto p =
        write_file("appended.vtp",
                   "<VTKFile type=\"PolyData\" byte_order=\"LittleEndian\" header_type=\"UInt64\"><PolyData>"
                   "<Piece NumberOfPoints=\"3\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                   "format=\"appended\" offset=\"0\"/></Points><PointData><DataArray type=\"Int32\" "
                   "Name=\"tag\" format=\"appended\" offset=\"" +
                       std::to_string(block_pos.size()) +
                       "\"/></PointData></Piece></PolyData><AppendedData encoding=\"raw\">_" + raw +
                       "</AppendedData></VTKFile>");
    SnapshotReadOptions o;
    o.time = 2.0;
    o.select.push_back(parse_field_selection("tag=1"));
    const auto s = read_particle_snapshots(p, o);
    EXPECT_EQ(s[0].x, (std::vector<double>{kX[0], kX[2]}));
    EXPECT_EQ(s[0].y, (std::vector<double>{kY[0], kY[2]}));
}

TEST(ParticleSnapshots, TecplotPointZonesWithSolutionTime) {
    const auto p = write_file("point.dat",
                              "TITLE=\"run\"\nVARIABLES = \"X\", \"Y\", \"P\"\n"
                              "ZONE T=\"soil\", I=2, DATAPACKING=POINT, SOLUTIONTIME=0.1\n"
                              "0.0025 0.0025 1\n0.0075 0.0075 2\n"
                              "ZONE T=\"water\", I=1, DATAPACKING=POINT, SOLUTIONTIME=0.1\n0.5 0.5 0\n"
                              "ZONE T=\"soil\", I=1, DATAPACKING=POINT, SOLUTIONTIME=0.2\n0.0125 0.0025 3\n");
    SnapshotReadOptions o;
    o.zone = "soil";
    const auto s = read_particle_snapshots(p, o);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_DOUBLE_EQ(s[0].time, 0.1);
    EXPECT_EQ(s[0].x, (std::vector<double>{0.0025, 0.0075}));
    EXPECT_DOUBLE_EQ(s[1].time, 0.2);
    EXPECT_EQ(s[1].y, (std::vector<double>{0.0025}));
}

TEST(ParticleSnapshots, TecplotBlockZonesWithTimeInTheTitleAndAnUnwrittenLastVariable) {
    // As the Wang et al. (2017) code writes its soil file: VARIABLES over several lines before every zone,
    // F=BLOCK, the time in the title, wall particles tagged by a zone variable, a declared variable (psi)
    // without its block.
    std::string zone;
    for (double t : {0.0, 0.02}) {
        zone += " VARIABLES=\"X\",\"Y\",\n \"zone\" \n  \"psi\" \n";
        zone += " ZONE T=\"time    " + std::to_string(t) + "  \" I=         3  F=BLOCK\n";
        zone += "   2.5E-003   7.5E-003   1.25E-002\n   2.5E-003 7.5E-003\n 2.5E-003\n 1 2 2\n";
    }
    const auto p = write_file("soil.dat", zone);
    SnapshotReadOptions o;
    o.select.push_back(parse_field_selection("zone=2"));
    const auto s = read_particle_snapshots(p, o);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_DOUBLE_EQ(s[1].time, 0.02);
    EXPECT_EQ(s[1].x, (std::vector<double>{0.0075, 0.0125}));
    EXPECT_EQ(s[1].y, (std::vector<double>{0.0075, 0.0025}));
}

TEST(ParticleSnapshots, ConversionUsesGranvalsSurfaceDefinition) {
    ParticleSnapshot a{"a", 0.0, kX, kY}, b{"b", 0.1, {0.0025, 0.0175}, {0.0025, 0.0025}};
    ProfileFromParticlesOptions o;
    o.particle_dx = 0.005;
    o.length = 0.03;
    o.gate_x = 0.005;
    const auto series = profile_series_from_snapshots({a, b}, o);
    ASSERT_EQ(series.nt(), 2u);
    ASSERT_EQ(series.nx(), 6u);
    granval::sph::ParticleSet<2, double> set;
    for (std::size_t i = 0; i < kX.size(); ++i)
        set.add({kX[i], kY[i]}, 0.0, 0.0, static_cast<std::int64_t>(i));
    const auto want = granval::sph::surface_profile(set, 0.005, 6, 0.005, 0.005, +1, 0.01);
    for (std::size_t k = 0; k < 6; ++k)
        EXPECT_EQ(series.h_at(0, k), want.h[k]);
    EXPECT_EQ(series.front[0], want.front);
    EXPECT_DOUBLE_EQ(series.h_at(0, 1), 0.01); // the raised middle particle tops at 0.0075 + 0.0025
    // The front walks across two empty bins (max gap 2 dx) to the far particle: 0.0175 + 0.0025.
    EXPECT_DOUBLE_EQ(series.front[1], 0.02);
}

TEST(ParticleSnapshots, BadInputIsNamed) {
    auto message = [](auto&& f) {
        try {
            f();
        } catch (const granval::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const auto unknown = write_file("run.xyz", "x,y\n0,0\n");
    EXPECT_NE(message([&] { read_particle_snapshots(unknown, {}); }).find("unknown format"),
              std::string::npos);
    const auto notime = write_file("notime.csv", "x,y\n0.1,0.1\n");
    EXPECT_NE(message([&] { read_particle_snapshots(notime, {}); }).find("no time"), std::string::npos);
    const auto empty = write_file("empty.csv", "t,x,y\n");
    SnapshotReadOptions o;
    o.time = 0.0;
    const auto snaps = read_particle_snapshots(empty, o);
    ProfileFromParticlesOptions c;
    c.particle_dx = 0.005;
    EXPECT_NE(message([&] { profile_series_from_snapshots(snaps, c); }).find("no particles"),
              std::string::npos);
    const auto nonfinite = write_file("nan.csv", "t,x,y\n0,nan,0.1\n");
    EXPECT_NE(message([&] {
                  profile_series_from_snapshots(read_particle_snapshots(nonfinite, {}), c);
              }).find("coordinates must be finite"),
              std::string::npos);
    ParticleSnapshot late{"late.csv", 0.2, {0.0}, {0.0}}, early{"early.csv", 0.1, {0.0}, {0.0}};
    const std::string order = message([&] { profile_series_from_snapshots({late, early}, c); });
    EXPECT_NE(order.find("increasing time order"), std::string::npos) << order;
    EXPECT_NE(order.find("early.csv"), std::string::npos) << order;
    const auto shortpoint =
        write_file("short.dat", "VARIABLES=\"X\",\"Y\"\nZONE I=2, F=POINT, SOLUTIONTIME=0\n0 0\n0\n");
    EXPECT_NE(message([&] { read_particle_snapshots(shortpoint, {}); }).find("3 values, expected 4"),
              std::string::npos);
    const auto badbase64 =
        write_file("bad.vtp", "<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"1\"><Points>"
                              "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"binary\">"
                              "AAAA</DataArray></Points></Piece></PolyData></VTKFile>");
    EXPECT_NE(message([&] { read_particle_snapshots(badbase64, o); }).find("byte-count header"),
              std::string::npos);
}
