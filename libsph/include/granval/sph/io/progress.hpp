#pragma once
// Progress on stderr: step, simulated time / end time, dt, particle-steps per second, ETA. One line a second
// on a terminal (rewritten in place), one line every 10 s otherwise (logs stay readable).
#include <chrono>
#include <cstdio>
#include <unistd.h>

namespace granval::sph {

class Progress {
public:
    Progress(bool quiet, double end_time) : quiet_(quiet), end_(end_time), tty_(isatty(2) != 0) {}

    void update(long step, double t, double dt, std::size_t particles) {
        if (quiet_) return;
        const auto now = std::chrono::steady_clock::now();
        if (!started_) {
            started_ = true;
            t_start_ = t;
            begin_ = last_ = now;
            step_start_ = step;
            return;
        }
        const double since = std::chrono::duration<double>(now - last_).count();
        if (since < (tty_ ? 1.0 : 10.0)) return;
        last_ = now;
        const double elapsed = std::chrono::duration<double>(now - begin_).count();
        const double rate = static_cast<double>(step - step_start_) * static_cast<double>(particles) / elapsed;
        const double eta = t > t_start_ ? elapsed * (end_ - t) / (t - t_start_) : 0.0;
        const long e = static_cast<long>(eta);
        std::fprintf(stderr, "%sstep %ld | t %.5f / %.5f s | dt %.3e s | %.3g particle-steps/s | ETA %ld:%02ld:%02ld%s",
                     tty_ ? "\r" : "", step, t, end_, dt, rate, e / 3600, (e / 60) % 60, e % 60, tty_ ? "   " : "\n");
        std::fflush(stderr);
        printed_ = true;
    }

    void done() {
        if (!quiet_ && tty_ && printed_) std::fprintf(stderr, "\n");
    }

private:
    bool quiet_;
    double end_;
    bool tty_;
    bool started_ = false, printed_ = false;
    double t_start_ = 0.0;
    long step_start_ = 0;
    std::chrono::steady_clock::time_point begin_, last_;
};

} // namespace granval::sph
