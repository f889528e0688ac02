#pragma once
// SHA-256 (FIPS 180-4) of input files: the one content hash of granval (footage provenance, the report's
// reproducibility facts).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace granval {

/// Lower-case hex SHA-256 digest of the bytes.
std::string sha256_hex(std::string_view bytes);

/// SHA-256 of a file's content; throws granval::Error naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

/// SHA-256 of the files' contents concatenated in the order given (a folder of numbered frames as one input).
std::string sha256_files(const std::vector<std::filesystem::path>& paths);

} // namespace granval
