// The JSON value and the SHA-256 content hash that every part of granval shares (libcore).
#include "error_of.hpp"
#include "granval/core/hash.hpp"
#include "granval/core/json.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

using granval::Json;
using granval::sha256_hex;
using granval::test::error_of;

TEST(Json, RoundTripKeepsStructureAndWritesNaNAsNull) {
    Json j = Json::object();
    j["name"] = "a \"quoted\"\nline";
    j["values"] = Json::numbers({1.0, 0.1, std::nan("")});
    j["nested"]["flag"] = true;
    const Json r = Json::parse(j.dump(2), "test");
    EXPECT_EQ(r.at("name").string(), "a \"quoted\"\nline");
    EXPECT_DOUBLE_EQ(r.at("values").items()[1].number(), 0.1);
    EXPECT_TRUE(std::isnan(r.at("values").items()[2].number()));
    EXPECT_TRUE(r.at("nested").at("flag").boolean());
    EXPECT_NE(j.dump(0).find("null"), std::string::npos);
    EXPECT_NE(error_of([] {
                  Json::parse("{\"a\": [1, 2,]}", "bad.json");
              }).find("bad.json: invalid JSON at line 1"),
              std::string::npos);
}

TEST(Hash, Sha256KnownVectors) {
    EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Hash, FolderHashCoversItsFilesInOrder) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("granval_hash_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "frame_0001.png") << "ab";
    std::ofstream(dir / "frame_0002.png") << "c";
    const std::string folder = granval::sha256_files({dir / "frame_0001.png", dir / "frame_0002.png"});
    EXPECT_EQ(folder, sha256_hex("abc"));
    EXPECT_NE(folder, granval::sha256_files({dir / "frame_0002.png", dir / "frame_0001.png"}));
    EXPECT_EQ(granval::sha256_file(dir / "frame_0001.png"), sha256_hex("ab"));
    EXPECT_NE(error_of([&] { (void)granval::sha256_file(dir / "missing.png"); }).find("missing.png"),
              std::string::npos);
    fs::remove_all(dir);
}
