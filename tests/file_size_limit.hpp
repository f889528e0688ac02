#pragma once
// A file-size limit for the calling process (what `ulimit -f` sets), for tests of failed writes: a write past
// it fails with EFBIG, as a write to a full disk fails with ENOSPC. SIGXFSZ is ignored so the write returns
// the error instead of killing the process; the limit is lifted again when the guard goes.
#include <csignal>
#include <sys/resource.h>

namespace granval::test {

class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        getrlimit(RLIMIT_FSIZE, &old_);
        rlimit lower = old_;
        lower.rlim_cur = bytes;
        setrlimit(RLIMIT_FSIZE, &lower);
    }
    ~FileSizeLimit() {
        setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, old_handler_);
    }
    FileSizeLimit(const FileSizeLimit&) = delete;
    FileSizeLimit& operator=(const FileSizeLimit&) = delete;

private:
    rlimit old_{};
    void (*old_handler_)(int) = nullptr;
};

} // namespace granval::test
