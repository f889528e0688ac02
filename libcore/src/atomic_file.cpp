#include "granval/core/atomic_file.hpp"

#include "granval/core/error.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

namespace granval {

namespace fs = std::filesystem;

std::string system_cause(std::string_view fallback) {
    const int err = errno;
    return err != 0 ? std::string(std::strerror(err)) : std::string(fallback);
}

AtomicFile::AtomicFile(fs::path final_path) : final_(std::move(final_path)) {
    temp_ = final_;
    temp_ += ".partial";
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void AtomicFile::commit() {
    std::error_code ec;
    fs::rename(temp_, final_, ec);
    if (ec) throw Error("cannot rename '" + temp_.string() + "' to '" + final_.string() + "': " + ec.message());
    committed_ = true;
}

void write_text_atomic(const fs::path& path, std::string_view text) {
    AtomicFile file(path);
    {
        errno = 0;
        std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
        if (!out)
            throw Error("cannot write '" + path.string() +
                        "': " + system_cause("the folder is missing or not writable"));
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        out.close();
        if (!out)
            throw Error("cannot write '" + path.string() + "': " + system_cause("write failed") +
                        " (the file was not written)");
    }
    file.commit();
}

void ensure_writable_directory(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw Error("cannot create output folder '" + dir.string() + "': " +
                    (ec ? ec.message() : std::string("a file of that name exists")));
    const fs::path probe = dir / ".granval-write-test";
    {
        std::ofstream out(probe);
        if (!out) throw Error("output folder '" + dir.string() + "' is not writable");
    }
    fs::remove(probe, ec);
}

} // namespace granval
