// CPU load from /proc/stat (cpu_load.hpp).
#include "granval/core/cpu_load.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace granval {

std::optional<CpuTimes> parse_proc_stat(std::string_view text) {
    std::istringstream in{std::string(text)};
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("cpu ", 0) != 0) continue;
        std::istringstream f(line.substr(4));
        // user nice system idle iowait irq softirq steal
        long long v[8] = {};
        int read = 0;
        while (read < 8 && f >> v[read])
            ++read;
        if (read < 4) return std::nullopt;
        CpuTimes t;
        t.busy = v[0] + v[2] + v[5] + v[6] + v[7];
        for (int i = 0; i < read; ++i)
            t.total += v[i];
        return t;
    }
    return std::nullopt;
}

std::optional<double> others_busy(const CpuTimes& before, const CpuTimes& after, double self_seconds,
                                  double tick, int cores) {
    if (!(after.total > before.total) || !(tick > 0) || cores < 1) return std::nullopt;
    // wall seconds per core in the interval; the whole machine's busy seconds less this process's own
    const double span = static_cast<double>(after.total - before.total) / (tick * cores);
    const double busy = static_cast<double>(after.busy - before.busy) / tick - self_seconds;
    return std::max(0.0, busy / span);
}

int threads_for_load(int cores, double others_busy) {
    const int n = std::max(1, cores);
    if (!std::isfinite(others_busy)) return n;
    const long free = std::lround(static_cast<double>(n) - std::max(0.0, others_busy));
    return static_cast<int>(std::clamp<long>(free, 1, n));
}

namespace {

std::optional<CpuTimes> read_proc_stat() {
    std::ifstream f("/proc/stat");
    if (!f) return std::nullopt;
    std::stringstream s;
    s << f.rdbuf();
    return parse_proc_stat(s.str());
}

double self_cpu_seconds() {
    rusage u{};
    if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
    auto sec = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    return sec(u.ru_utime) + sec(u.ru_stime);
}

} // namespace

CpuLoadMonitor::CpuLoadMonitor(int cores)
    : cores_(std::max(1, cores)), last_(read_proc_stat()), last_self_(self_cpu_seconds()) {}

std::optional<double> CpuLoadMonitor::others_busy() {
    const std::optional<CpuTimes> now = read_proc_stat();
    const double self = self_cpu_seconds();
    std::optional<double> result;
    if (now && last_)
        result = granval::others_busy(*last_, *now, self - last_self_,
                                      static_cast<double>(sysconf(_SC_CLK_TCK)), cores_);
    last_ = now;
    last_self_ = self;
    return result;
}

int CpuLoadMonitor::threads() {
    const std::optional<double> others = others_busy();
    return others ? threads_for_load(cores_, *others) : cores_;
}

} // namespace granval
