// Benchmark of the two-fluid step (not a test): particle-steps per second of a submerged collapse case
// (soil + water particles; walls excluded from the count), the time step, and the wall time one simulated
// second would take, for a case file at a given resolution and thread count; and the peak resident memory
// per particle. A step advances every particle by the water's dt (the soil in sub-steps, sph.soil_substeps),
// so compare the wall time per simulated second across sub-step settings, not the particle-steps. A dry
// case (no water) runs the soil solver alone and prints the same line.
//   bench_two_fluid CASE.toml DX THREADS STEPS [key=value ...]     (sph.precision=float for float)
#include "granval/core/schema.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/solvers/two_fluid_solver.hpp"
#include "resident_memory.hpp"

#include <chrono>
#include <cstdio>
#include <omp.h>
#include <string>
#include <utility>
#include <vector>

namespace {

template <class Solver>
std::size_t moving_particles(const Solver& solver) {
    if constexpr (requires { solver.water(); })
        return solver.soil().size() + solver.water().size();
    else
        return solver.soil().size();
}

template <class Solver>
void run(const granval::sph::CaseSpec& spec, int steps) {
    using Real = decltype(std::declval<Solver&>().step(1.0f));
    Solver solver(spec);
    solver.initialise();
    solver.release();
    for (int i = 0; i < 20; ++i)
        solver.step(Real(1)); // warm-up, and past the release transient's first steps
    const double t_start = solver.time();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i)
        solver.step(Real(1));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double simulated = solver.time() - t_start;
    const std::size_t particles = moving_particles(solver);
    const double n = static_cast<double>(particles);
    std::size_t water = 0, water_walls = 0;
    int substeps = 1;
    if constexpr (requires { solver.water(); }) {
        water = solver.water().size();
        water_walls = solver.water_wall().size();
        substeps = solver.last_substeps();
    }
    const double peak_kib = static_cast<double>(granval::bench::resident_kib("VmHWM:"));
    std::printf("peak resident memory %.0f MiB, %.0f bytes per particle\n", peak_kib / 1024.0,
                peak_kib * 1024.0 / n);
    std::printf(
        "%s %s dx %.5g m: soil %zu water %zu (walls %zu + %zu not counted), %d threads, %d steps in %.2f s: "
        "%.3e particle-steps/s, mean dt %.3e s (soil sub-steps %d), %.0f s of wall time per simulated "
        "second\n",
        spec.name.c_str(), granval::sph::name(spec.precision), spec.dx, solver.soil().size(), water,
        solver.wall().size(), water_walls, omp_get_max_threads(), steps, wall, n * steps / wall,
        simulated / steps, substeps, wall / simulated);
}

template <class Real, class Kernel>
void run_case(const granval::sph::CaseSpec& spec, int steps) {
    if (spec.submerged())
        run<granval::sph::TwoFluidSolver<2, Real, Kernel>>(spec, steps);
    else
        run<granval::sph::SoilSolver<2, Real, Kernel>>(spec, steps);
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 5) {
        std::fprintf(stderr, "usage: bench_two_fluid CASE.toml DX THREADS STEPS [key=value ...]\n");
        return 2;
    }
    std::vector<std::string> sets{"sph.dx=" + std::string(argv[2])};
    for (int i = 5; i < argc; ++i)
        sets.emplace_back(argv[i]);
    const granval::config::Config cfg = granval::config::load(granval::sph::case_schema(), argv[1], sets);
    const granval::sph::CaseSpec spec = granval::sph::resolve_case(cfg);
    if (!spec.soil.present) {
        std::fprintf(stderr, "bench_two_fluid: %s has no soil column (bench_sph measures water alone)\n",
                     argv[1]);
        return 2;
    }
    omp_set_num_threads(std::stoi(argv[3]));
    const int steps = std::stoi(argv[4]);
    using namespace granval::sph;
    if (spec.precision == granval::sph::Precision::float32) {
        if (spec.kernel == granval::sph::KernelKind::cubic_spline)
            run_case<float, CubicSpline<2, float>>(spec, steps);
        else
            run_case<float, WendlandC2<2, float>>(spec, steps);
    } else {
        if (spec.kernel == granval::sph::KernelKind::cubic_spline)
            run_case<double, CubicSpline<2, double>>(spec, steps);
        else
            run_case<double, WendlandC2<2, double>>(spec, steps);
    }
    return 0;
}
