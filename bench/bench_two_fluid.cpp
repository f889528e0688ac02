// Benchmark of the two-fluid step (not a test): particle-steps per second of a submerged collapse case
// (soil + water particles; walls excluded from the count), the time step, and the wall time one simulated
// second would take, for a case file at a given resolution and thread count. A step advances every particle
// by the water's dt (the soil in sub-steps, sph.soil_substeps), so compare the wall time per simulated second
// across sub-step settings, not the particle-steps.
//   bench_two_fluid CASE.toml DX THREADS STEPS [key=value ...]     (sph.precision=float for float)
#include "granval/core/schema.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/solvers/two_fluid_solver.hpp"

#include <chrono>
#include <cstdio>
#include <omp.h>
#include <string>
#include <vector>

namespace {

template <class Real, class Kernel>
void run(const granval::sph::CaseSpec& spec, int steps) {
    granval::sph::TwoFluidSolver<2, Real, Kernel> solver(spec);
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
    const double n = static_cast<double>(solver.soil().size() + solver.water().size());
    std::printf(
        "%s %s dx %.5g m: soil %zu water %zu (walls %zu + %zu not counted), %d threads, %d steps in %.2f s: "
        "%.3e particle-steps/s, mean dt %.3e s (soil sub-steps %d), %.0f s of wall time per simulated "
        "second\n",
        spec.name.c_str(), granval::sph::name(spec.precision), spec.dx, solver.soil().size(), solver.water().size(),
        solver.wall().size(), solver.water_wall().size(), omp_get_max_threads(), steps, wall,
        n * steps / wall, simulated / steps, solver.last_substeps(), wall / simulated);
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
    omp_set_num_threads(std::stoi(argv[3]));
    const int steps = std::stoi(argv[4]);
    using namespace granval::sph;
    if (spec.precision == granval::sph::Precision::float32) {
        if (spec.kernel == granval::sph::KernelKind::cubic_spline)
            run<float, CubicSpline<2, float>>(spec, steps);
        else
            run<float, WendlandC2<2, float>>(spec, steps);
    } else {
        if (spec.kernel == granval::sph::KernelKind::cubic_spline)
            run<double, CubicSpline<2, double>>(spec, steps);
        else
            run<double, WendlandC2<2, double>>(spec, steps);
    }
    return 0;
}
