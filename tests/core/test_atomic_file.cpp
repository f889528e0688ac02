#include "file_size_limit.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

TEST(AtomicFile, NothingAppearsUnderTheFinalNameUntilCommit) {
    const fs::path path = fs::temp_directory_path() / "granval_atomic.txt";
    fs::remove(path);
    {
        granval::AtomicFile f(path);
        std::ofstream(f.temp_path()) << "half";
        EXPECT_FALSE(fs::exists(path));
    } // abandoned: the temporary goes, nothing is left
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));
    granval::write_text_atomic(path, "whole");
    std::ifstream in(path);
    std::string s;
    in >> s;
    EXPECT_EQ(s, "whole");
    fs::remove(path);
}

TEST(AtomicFile, UnwritableFolderIsAnError) {
    EXPECT_THROW(granval::write_text_atomic("/nonexistent-folder/x.txt", "x"), granval::Error);
    EXPECT_THROW(granval::ensure_writable_directory("/proc/granval-cannot-be-here"), granval::Error);
}

TEST(AtomicFile, AFailedWriteKeepsThePreviousFileAndNamesTheCause) {
    const fs::path path =
        fs::temp_directory_path() / ("granval_atomic_limit_" + std::to_string(getpid()) + ".txt");
    granval::write_text_atomic(path, "old");
    std::string message;
    {
        const granval::test::FileSizeLimit limit(4096);
        try {
            granval::write_text_atomic(path, std::string(1 << 20, 'x'));
        } catch (const granval::Error& e) {
            message = e.what();
        }
    }
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("File too large"), std::string::npos) << message;
    std::ifstream in(path);
    std::string s;
    in >> s;
    EXPECT_EQ(s, "old") << "the file under the final name is the one written before";
    EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));
    fs::remove(path);
}
