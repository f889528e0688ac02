#include "file_size_limit.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/core/profile_series.hpp"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <limits>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using granval::ProfileSeries;

namespace {

ProfileSeries sample_series() {
    ProfileSeries s;
    s.x = {0.0, 0.01, 0.02, 0.03};
    s.t = {0.0, 0.5};
    s.h = {0.08, 0.08, 0.0, 0.0, 0.05, 0.03, 0.01, std::nan("")};
    s.front = {0.01, 0.025};
    s.source = "experiment";
    s.gate_x = 0.01;
    s.flow_direction = -1;
    s.t0 = 1.234;
    s.column_height = 0.08;
    s.column_length = 0.06;
    s.provenance["file"] = "clip.mp4";
    return s;
}

fs::path temp_file(const std::string& name) { return fs::temp_directory_path() / ("granval_test_" + name); }

} // namespace

TEST(ProfileSeries, WriteReadRoundTripKeepsEveryField) {
    const fs::path path = temp_file("roundtrip.h5");
    const ProfileSeries s = sample_series();
    granval::write_profile_series(path, s);
    EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));
    const ProfileSeries r = granval::read_profile_series(path);
    EXPECT_EQ(r.x, s.x);
    EXPECT_EQ(r.t, s.t);
    ASSERT_EQ(r.h.size(), s.h.size());
    for (std::size_t i = 0; i < s.h.size(); ++i) {
        if (std::isnan(s.h[i])) EXPECT_TRUE(std::isnan(r.h[i]));
        else EXPECT_DOUBLE_EQ(r.h[i], s.h[i]);
    }
    EXPECT_EQ(r.front, s.front);
    EXPECT_EQ(r.source, "experiment");
    EXPECT_EQ(r.flow_direction, -1);
    EXPECT_DOUBLE_EQ(r.gate_x, 0.01);
    EXPECT_DOUBLE_EQ(r.t0, 1.234);
    EXPECT_DOUBLE_EQ(r.column_height, 0.08);
    EXPECT_EQ(r.provenance.at("file"), "clip.mp4");
    EXPECT_DOUBLE_EQ(r.runout(1), 0.015);
    fs::remove(path);
}

TEST(ProfileSeries, FileLayoutIsTheContract) {
    const fs::path path = temp_file("layout.h5");
    granval::write_profile_series(path, sample_series());
    namespace h5 = granval::h5;
    h5::Handle f = h5::open_file(path);
    h5::Handle g = h5::open_group(f, "profiles");
    std::vector<hsize_t> dims;
    h5::read_dataset<double>(g, "h", &dims);
    ASSERT_EQ(dims.size(), 2u);
    EXPECT_EQ(dims[0], 2u); // nt
    EXPECT_EQ(dims[1], 4u); // nx
    EXPECT_EQ(h5::read_attribute_string(g, "units").value(), "SI");
    EXPECT_EQ(h5::read_attribute_int(g, "schema_version").value(), granval::kProfileSchemaVersion);
    EXPECT_EQ(h5::read_attribute_string(g, "source").value(), "experiment");
    fs::remove(path);
}

TEST(ProfileSeries, RejectsInconsistentShapesAndAttributes) {
    ProfileSeries s = sample_series();
    s.h.pop_back();
    EXPECT_THROW(s.validate("test"), granval::Error);
    s = sample_series();
    s.x = {0.0, 0.02, 0.01, 0.03};
    EXPECT_THROW(s.validate("test"), granval::Error);
    s = sample_series();
    s.flow_direction = 0;
    EXPECT_THROW(s.validate("test"), granval::Error);
    s = sample_series();
    s.source = "guess";
    EXPECT_THROW(s.validate("test"), granval::Error);
    s = sample_series();
    s.h[0] = -1.0;
    EXPECT_THROW(s.validate("test"), granval::Error);
}

TEST(ProfileSeries, ReadingAnotherSchemaVersionOrUnitsFailsByName) {
    const fs::path path = temp_file("version.h5");
    granval::write_profile_series(path, sample_series());
    {
        namespace h5 = granval::h5;
        h5::Handle f = h5::open_file(path, true);
        h5::Handle g = h5::open_group(f, "profiles");
        h5::write_attribute(g, "schema_version", std::int64_t{99});
    }
    try {
        granval::read_profile_series(path);
        FAIL() << "expected an error";
    } catch (const granval::Error& e) {
        EXPECT_NE(std::string(e.what()).find("schema_version is 99"), std::string::npos) << e.what();
    }
    granval::write_profile_series(path, sample_series());
    {
        namespace h5 = granval::h5;
        h5::Handle f = h5::open_file(path, true);
        h5::Handle g = h5::open_group(f, "profiles");
        h5::write_attribute(g, "units", std::string("mm"));
    }
    EXPECT_THROW(granval::read_profile_series(path), granval::Error);
    fs::remove(path);
}

TEST(ProfileSeries, MissingFileOrGroupIsAClearError) {
    EXPECT_THROW(granval::read_profile_series(temp_file("does_not_exist.h5")), granval::Error);
    const fs::path path = temp_file("nogroup.h5");
    { granval::h5::Handle f = granval::h5::create_file(path); }
    try {
        granval::read_profile_series(path);
        FAIL();
    } catch (const granval::Error& e) {
        EXPECT_NE(std::string(e.what()).find("/profiles"), std::string::npos);
    }
    fs::remove(path);
}

TEST(ProfileSeries, AFailedWriteLeavesNothingUnderTheFinalName) {
    // Under a file-size limit (a full disk behaves alike) the HDF5 writes or the close fail: the error names
    // the file and the cause, no file appears under the final name, and the process exits cleanly after.
    const fs::path path = temp_file("limit_" + std::to_string(getpid()) + ".h5");
    ProfileSeries s = sample_series();
    s.x.clear();
    for (int i = 0; i < 2000; ++i)
        s.x.push_back(0.001 * i);
    s.t.clear();
    for (int i = 0; i < 100; ++i)
        s.t.push_back(0.01 * i);
    s.h.assign(s.x.size() * s.t.size(), 0.05);
    s.front.assign(s.t.size(), 0.1);
    std::string message;
    {
        const granval::test::FileSizeLimit limit(64 * 1024);
        try {
            granval::write_profile_series(path, s);
        } catch (const granval::Error& e) {
            message = e.what();
        }
    }
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("File too large"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));
    granval::write_profile_series(path, s); // without the limit it writes
    EXPECT_EQ(granval::read_profile_series(path).nt(), s.t.size());
    fs::remove(path);
}

TEST(ProfileSeries, RefusesNonFiniteAndAbsurdHeightsAndConfidenceByFrame) {
    auto error_of = [](const ProfileSeries& s) {
        try {
            s.validate("series 'x.h5'");
        } catch (const granval::Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    ProfileSeries s = sample_series();
    s.h[5] = std::numeric_limits<double>::infinity();
    std::string m = error_of(s);
    EXPECT_NE(m.find("x.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("frame 1"), std::string::npos) << m;
    EXPECT_NE(m.find("inf"), std::string::npos) << m;
    s = sample_series();
    s.h[2] = 1e300;
    m = error_of(s);
    EXPECT_NE(m.find("frame 0"), std::string::npos) << m;
    EXPECT_NE(m.find("1e+300"), std::string::npos) << m;
    s = sample_series();
    s.confidence.assign(s.h.size(), 0.5);
    EXPECT_EQ(error_of(s), "");
    s.confidence[6] = 5.0;
    m = error_of(s);
    EXPECT_NE(m.find("'confidence'"), std::string::npos) << m;
    EXPECT_NE(m.find("frame 1"), std::string::npos) << m;
    s = sample_series();
    s.front[0] = -std::numeric_limits<double>::infinity();
    EXPECT_NE(error_of(s).find("'front'"), std::string::npos);
}
