// Benchmark of the water solver (not a test): particle-steps per second of the Martin & Moyce dam break at
// a given particle count, thread count and precision, and the resident memory after a short and a longer
// run (memory must not grow with the step count).
//   bench_sph PARTICLES THREADS STEPS [double|float]
#include "granval/core/schema.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/solvers/water_solver.hpp"
#include "resident_memory.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

using granval::bench::resident_kib;

template <class Real>
void run(double particles, int threads, int steps) {
    using namespace granval;
    const double a = 0.05715;
    const double dx = a * std::sqrt(2.0 / particles); // column a x 2a holds 2 (a/dx)^2 particles
    const std::string toml = "[tank]\nlength = 0.5715\nheight = 0.2\n[water]\ncolumn_length = 0.05715\n"
                             "column_height = 0.1143\n[sph]\ndx = " + config::format_real(dx) + "\n[time]\nend = 1.0\n";
    const sph::CaseSpec spec = sph::resolve_case(config::parse(sph::case_schema(), toml, "bench"));
    omp_set_num_threads(threads);
    sph::WaterSolver<2, Real, sph::WendlandC2<2, Real>> solver(solver_inputs(spec));
    solver.initialise();
    for (int i = 0; i < 5; ++i) solver.step(Real(1)); // warm-up
    const long rss_short = resident_kib("VmRSS:");
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) solver.step(Real(1));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long rss_long = resident_kib("VmRSS:");
    const double n = static_cast<double>(solver.fluid().size());
    std::printf("%-7s %9.0f fluid %7zu wall %2d threads %5d steps %8.3f s  %.3e particle-steps/s  %.1f ns/particle-step"
                "  RSS %ld -> %ld KiB  peak %ld KiB\n",
                sizeof(Real) == 8 ? "double" : "float", n, solver.wall().size(), threads, steps, wall,
                n * steps / wall, 1e9 * wall / (n * steps), rss_short, rss_long, resident_kib("VmHWM:"));
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: bench_sph PARTICLES THREADS STEPS [double|float]\n");
        return 2;
    }
    const double particles = std::stod(argv[1]);
    const int threads = std::stoi(argv[2]);
    const int steps = std::stoi(argv[3]);
    const std::string precision = argc > 4 ? argv[4] : "double";
    if (precision == "float") run<float>(particles, threads, steps);
    else run<double>(particles, threads, steps);
    return 0;
}
