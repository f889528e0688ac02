// The machine-load reading behind the automatic thread count (cpu_load.hpp).
#include "granval/core/cpu_load.hpp"

#include <algorithm>
#include <chrono>
#include <gtest/gtest.h>
#include <thread>

using granval::CpuLoadMonitor;
using granval::parse_proc_stat;
using granval::threads_for_load;

TEST(CpuLoad, ParsesTheAggregateLineAndLeavesNiceAndIdleOut) {
    const auto t =
        parse_proc_stat("cpu  100 50 20 1000 7 3 2 1 0 0\ncpu0 50 25 10 500 3 1 1 0 0 0\nintr 1\n");
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(t->busy, 100 + 20 + 3 + 2 + 1);
    EXPECT_EQ(t->total, 100 + 50 + 20 + 1000 + 7 + 3 + 2 + 1);
    EXPECT_FALSE(parse_proc_stat("cpu0 1 2 3 4\n").has_value()); // no aggregate line
    EXPECT_FALSE(parse_proc_stat("cpu  1 x\n").has_value());
}

TEST(CpuLoad, ThreadsAreTheCoresOthersLeaveFree) {
    EXPECT_EQ(threads_for_load(2, 0.0), 2);
    EXPECT_EQ(threads_for_load(2, 0.4), 2);
    EXPECT_EQ(threads_for_load(2, 0.6), 1);
    EXPECT_EQ(threads_for_load(2, 1.0), 1);
    EXPECT_EQ(threads_for_load(2, 5.0), 1); // never fewer than one
    EXPECT_EQ(threads_for_load(16, 3.2), 13);
    EXPECT_EQ(threads_for_load(4, -1.0), 4);
}

TEST(CpuLoad, OwnWorkIsNotCountedAsOthers) {
    // 2 cores, 100 jiffies a second, 2 s of wall: 400 jiffies in all, 300 busy, of which this process 1 s.
    const granval::CpuTimes before{1000, 5000}, after{1300, 5400};
    const auto others = granval::others_busy(before, after, 1.0, 100.0, 2);
    ASSERT_TRUE(others.has_value());
    EXPECT_DOUBLE_EQ(*others, 1.0);                                              // (3 s busy - 1 s own) / 2 s
    EXPECT_DOUBLE_EQ(*granval::others_busy(before, after, 3.5, 100.0, 2), 0.0);  // never negative
    EXPECT_FALSE(granval::others_busy(after, after, 0.0, 100.0, 2).has_value()); // no time passed
}

TEST(CpuLoad, MonitorReadsThisMachine) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    CpuLoadMonitor monitor(cores);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto others = monitor.others_busy();
    ASSERT_TRUE(others.has_value()); // Linux: /proc/stat is there
    EXPECT_GE(*others, 0.0);
    const int t = monitor.threads();
    EXPECT_GE(t, 1);
    EXPECT_LE(t, cores);
}
