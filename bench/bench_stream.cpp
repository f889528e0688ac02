// Memory-bandwidth benchmark (not a test), STREAM-like: the copy, scale, add and triad kernels of McCalpin's
// STREAM over three float arrays far larger than the caches, on a given thread count; prints the best of the
// repetitions in GB/s per kernel (bytes read + written, no write-allocate counted). It gives the bandwidth
// floor of a two-fluid step in docs/benchmarks.md ("The floor").
//   bench_stream [MIB_PER_ARRAY=256] [THREADS=all] [REPS=10]
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <omp.h>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    const std::size_t mib = argc > 1 ? std::stoul(argv[1]) : 256;
    if (argc > 2) omp_set_num_threads(std::stoi(argv[2]));
    const int reps = argc > 3 ? std::stoi(argv[3]) : 10;
    const std::size_t n = mib * 1024 * 1024 / sizeof(float);
    std::vector<float> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) { // first touch by the thread that streams it
        a[i] = 1.0f;
        b[i] = 2.0f;
        c[i] = 0.0f;
    }
    const float s = 3.0f;
    struct Kernel {
        const char* name;
        double arrays; // arrays read + written per element
    };
    const Kernel kernels[4] = {{"copy", 2}, {"scale", 2}, {"add", 3}, {"triad", 3}};
    double best[4] = {1e30, 1e30, 1e30, 1e30};
    for (int r = 0; r < reps; ++r) {
        for (int k = 0; k < 4; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            float* pa = a.data();
            float* pb = b.data();
            float* pc = c.data();
            switch (k) {
            case 0:
#pragma omp parallel for simd schedule(static)
                for (std::size_t i = 0; i < n; ++i)
                    pc[i] = pa[i];
                break;
            case 1:
#pragma omp parallel for simd schedule(static)
                for (std::size_t i = 0; i < n; ++i)
                    pb[i] = s * pc[i];
                break;
            case 2:
#pragma omp parallel for simd schedule(static)
                for (std::size_t i = 0; i < n; ++i)
                    pc[i] = pa[i] + pb[i];
                break;
            default:
#pragma omp parallel for simd schedule(static)
                for (std::size_t i = 0; i < n; ++i)
                    pa[i] = pb[i] + s * pc[i];
                break;
            }
            best[k] = std::min(best[k],
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
    }
    std::printf("bench_stream: 3 x %zu MiB float arrays, %d threads, best of %d\n", mib,
                omp_get_max_threads(), reps);
    for (int k = 0; k < 4; ++k)
        std::printf("%-6s %8.2f GB/s\n", kernels[k].name,
                    kernels[k].arrays * static_cast<double>(n * sizeof(float)) / best[k] * 1e-9);
    std::printf("check %g\n", static_cast<double>(a[n / 2] + b[n / 3] + c[n / 5])); // keeps the loops
    return 0;
}
