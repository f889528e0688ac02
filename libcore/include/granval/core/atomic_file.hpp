#pragma once
// Output that never looks complete before it is: write to "<name>.partial", rename on commit.
#include <filesystem>
#include <string>
#include <string_view>

namespace granval {

class AtomicFile {
public:
    explicit AtomicFile(std::filesystem::path final_path);
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    /// Removes the temporary file unless commit() ran.
    ~AtomicFile();

    [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_; }
    [[nodiscard]] const std::filesystem::path& final_path() const { return final_; }
    /// Renames the temporary file onto the final name (atomic on one file system).
    void commit();

private:
    std::filesystem::path final_;
    std::filesystem::path temp_;
    bool committed_ = false;
};

/// The system's reason (strerror of errno) for the last failed call, or `fallback` when errno is 0.
std::string system_cause(std::string_view fallback);

/// Writes text to path atomically (written, closed and checked before the rename); throws granval::Error
/// naming the path on failure.
void write_text_atomic(const std::filesystem::path& path, std::string_view text);

/// Creates dir (and parents) and checks that a file can be created in it; throws naming the folder.
void ensure_writable_directory(const std::filesystem::path& dir);

} // namespace granval
