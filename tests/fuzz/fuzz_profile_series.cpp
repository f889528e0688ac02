// Fuzz harness: the profile-series reader (read_profile_series) on files whose content the input describes,
// one object per line, so that mutations reach the reader's contract checks rather than HDF5's own file
// parser (a third-party format library):
//   group NAME                       the group the objects go into (default "profiles")
//   data NAME D0 [D1] : V V ...      a dataset of doubles of shape [D0] or [D0, D1] (values cycled)
//   int NAME V / real NAME V / text NAME REST-OF-LINE    attributes of the group
#include "fuzz_harness.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/core/profile_series.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

const std::filesystem::path& scratch_file() {
    static const std::filesystem::path file = [] {
        std::string pattern =
            (std::filesystem::temp_directory_path() / "granval_fuzz_profiles_XXXXXX").string();
        if (!mkdtemp(pattern.data())) std::abort();
        return std::filesystem::path(pattern) / "series.h5";
    }();
    return file;
}

double number(const std::string& word) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    return end == word.c_str() ? 0.0 : v;
}

// Writes the file the input describes; false when the description cannot be written (not the reader's part).
bool write_described(const std::string& text, const std::filesystem::path& path) {
    using namespace granval;
    try {
        h5::Handle file = h5::create_file(path);
        h5::Handle group;
        std::istringstream in(text);
        std::string line;
        while (std::getline(in, line)) {
            std::istringstream words(line);
            std::string verb, name;
            words >> verb >> name;
            if (verb == "group") {
                if (name.empty() || h5::exists(file, name)) return false;
                group = h5::create_group(file, name);
                continue;
            }
            if (verb.empty() || name.empty()) continue;
            if (group.id() < 0) group = h5::create_group(file, "profiles");
            if (h5::exists(group, name) || h5::has_attribute(group, name)) continue;
            if (verb == "data") {
                std::vector<hsize_t> dims;
                std::string word;
                while (words >> word && word != ":") {
                    const double d = number(word);
                    if (dims.size() == 2 || !(d >= 0 && d <= 4096)) return false;
                    dims.push_back(static_cast<hsize_t>(d));
                }
                std::vector<double> values;
                while (words >> word)
                    values.push_back(number(word));
                if (dims.empty()) dims.push_back(values.size());
                hsize_t count = 1;
                for (hsize_t d : dims)
                    count *= d;
                if (count > 65536) return false;
                std::vector<double> data(count);
                for (hsize_t i = 0; i < count; ++i)
                    data[i] = values.empty() ? 0.0 : values[i % values.size()];
                h5::write_dataset(group, name, data.data(), dims);
            } else if (verb == "int") {
                std::string word;
                words >> word;
                const double v = number(word);
                h5::write_attribute(
                    group, name, std::isfinite(v) && std::abs(v) < 9e18 ? static_cast<std::int64_t>(v) : 0);
            } else if (verb == "real") {
                std::string word;
                words >> word;
                h5::write_attribute(group, name, number(word));
            } else if (verb == "text") {
                std::string rest;
                std::getline(words, rest);
                h5::write_attribute(group, name, rest.empty() ? rest : rest.substr(1));
            }
        }
        group.reset();
        h5::close_file(file, path);
        return true;
    } catch (const Error&) {
        return false;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& path = scratch_file();
    if (!write_described(std::string(reinterpret_cast<const char*>(data), size), path)) return 0;
    try {
        const granval::ProfileSeries s = granval::read_profile_series(path);
        (void)s.nt();
    } catch (const granval::Error&) {
    }
    return 0;
}
