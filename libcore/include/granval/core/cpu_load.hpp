#pragma once
// How many cores other processes are keeping busy, for picking the thread count of a parallel run.
//
// An OpenMP team needs every one of its threads at each barrier. On a machine whose cores are shared with
// other CPU-bound work, a thread that the scheduler has put aside holds the whole team for a time slice at
// every barrier, and a two-fluid step has dozens of them: with one competing process on two cores, two
// threads ran the step 3.5-6 times slower than on a quiet machine (docs/benchmarks.md, "Under load"). A run
// with the thread count left to granval (sph.threads = 0) therefore uses only the cores the others leave
// free, and checks again as it goes. The load is read from /proc/stat (Linux): the busy time of all cores
// (user, system, interrupts, steal; niced work yields to a normal-priority run and is not counted) less this
// process's own CPU time.
#include <optional>
#include <string_view>

namespace granval {

/// Jiffies summed over all cores, from the aggregate "cpu" line of /proc/stat.
struct CpuTimes {
    long long busy = 0;  ///< user + system + irq + softirq + steal (not nice, idle, iowait)
    long long total = 0; ///< every column up to steal
};

/// The aggregate line of a /proc/stat text; nullopt when there is none or it does not parse.
[[nodiscard]] std::optional<CpuTimes> parse_proc_stat(std::string_view text);

/// Cores' worth of CPU used by others between two samples of /proc/stat, given the CPU seconds this process
/// used in between, the clock tick (jiffies per second) and the core count; nullopt when no time passed.
[[nodiscard]] std::optional<double> others_busy(const CpuTimes& before, const CpuTimes& after,
                                                double self_seconds, double tick, int cores);

/// Threads to run on `cores` cores when other processes keep `others_busy` cores' worth busy: the cores
/// left free, rounded to the nearest, at least 1 and at most `cores`.
[[nodiscard]] int threads_for_load(int cores, double others_busy);

/// Samples the machine's load between calls.
class CpuLoadMonitor {
public:
    explicit CpuLoadMonitor(int cores);
    /// Cores' worth of CPU that other processes used since the last call (or since construction); nullopt
    /// when /proc/stat cannot be read or no time has passed.
    [[nodiscard]] std::optional<double> others_busy();
    /// threads_for_load over the interval since the last call; `cores` when the load is unknown.
    [[nodiscard]] int threads();

private:
    int cores_;
    std::optional<CpuTimes> last_;
    double last_self_ = 0.0; ///< this process's CPU seconds at the last call
};

} // namespace granval
