#pragma once
// Resident memory of the benchmark process, from /proc/self/status (Linux), for the benchmarks' memory
// figures.
#include <fstream>
#include <string>

namespace granval::bench {

/// The value in KiB of a /proc/self/status line such as "VmRSS:" (now) or "VmHWM:" (peak); 0 where absent.
inline long resident_kib(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string k;
    long v = 0;
    while (in >> k) {
        if (k == key) {
            in >> v;
            return v;
        }
        std::getline(in, k);
    }
    return 0;
}

} // namespace granval::bench
