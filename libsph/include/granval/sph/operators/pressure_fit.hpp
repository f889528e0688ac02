#pragma once
// The pore pressure and its gradient at a point, for the buoyancy on the soil (models/buoyancy.hpp): the
// weighted least-squares linear fit LinearFit2 of the pressures of nearby water and wall particles, weights
// V_j W_ij, its nine moments summed in lane blocks (pair_blocks.hpp) and solved in double. The fit is of
// p - p_ref, p_ref a reference pressure at the point given by the caller (the clear-water hydrostatic one):
// the summed values are then the local variation (the excess pressure and rho g |x_j - x_i|, tens of Pa), so
// the rounding of float sums does not grow with depth. At the tank's 0.1 m it does not matter yet: the float
// fit of a hydrostatic field is within 0.22 Pa/m of 9 810 Pa/m with and without the shift (test
// InFloatTheColumnFeelsItsBuoyantWeight...). Acts on: one point; from: the given source sets.
#include "granval/sph/models/buoyancy.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/pair_blocks.hpp"

#include <cmath>
#include <cstddef>
#include <initializer_list>

namespace granval::sph {

/// One source set of the fit: positions, volumes V_j, values p_j, the set's size and its cell list.
template <class Real>
struct FitSource {
    const Real *x, *y, *volume, *value;
    std::size_t size;
    const CellList<2, Real>* cells;
};

namespace detail {
inline constexpr std::size_t kFitMoments = 9; ///< the sums of LinearFit2, in its order

/// Adds one lane block of samples (arrays from the block's first candidate) to the fit around (xi, yi):
/// weights W_ij V_j, offsets x_j - x_i, values p_j - p_ref, into acc[moment * kPairLanes + l].
template <class Real, class Evaluator, class Lanes>
inline void fit_block(Lanes lanes, const Evaluator kernel_at, Real xi, Real yi, const Real* x, const Real* y,
                      const Real* volume, const Real* value, Real p_ref, int first, int last, Real* acc) {
    constexpr std::size_t L = kPairLanes<Real>;
    Real *const a0 = acc, *const a1 = acc + L, *const a2 = acc + 2 * L, *const a3 = acc + 3 * L,
                *const a4 = acc + 4 * L, *const a5 = acc + 5 * L, *const a6 = acc + 6 * L, *const a7 = acc + 7 * L,
                *const a8 = acc + 8 * L;
#pragma omp simd
    for (int l = 0; l < decltype(lanes)::value; ++l) {
        const Real dx = x[l] - xi, dy = y[l] - yi;
        const Real wk = kernel_at.W(std::sqrt(dx * dx + dy * dy)) * volume[l];
        const Real w = l >= first && l < last ? wk : Real(0);
        const Real f = value[l] - p_ref;
        a0[l] += w;
        a1[l] += w * dx;
        a2[l] += w * dy;
        a3[l] += w * dx * dx;
        a4[l] += w * dx * dy;
        a5[l] += w * dy * dy;
        a6[l] += w * f;
        a7[l] += w * dx * f;
        a8[l] += w * dy * f;
    }
}
} // namespace detail

/// The fit of the sources' values around (xi, yi) (header comment): value = p at the point (p_ref added
/// back), gradient = grad p; ok = false where the samples do not determine a plane (no water near).
/// kernel_at: the kernel's evaluator() (kernels.hpp).
template <class Real, class Evaluator>
[[nodiscard]] typename LinearFit2<Real>::Result fit_pressure(const Evaluator& kernel_at, Real xi, Real yi,
                                                             Real p_ref,
                                                             std::initializer_list<FitSource<Real>> sources) {
    constexpr std::size_t L = detail::kPairLanes<Real>;
    alignas(64) Real acc[detail::kFitMoments * L] = {};
    for (const FitSource<Real>& src : sources)
        src.cells->for_each_range({{xi, yi}}, [&](std::size_t b, std::size_t e) {
            detail::for_each_block<Real>(b, e, src.size, [&](auto lanes, std::size_t start, int first, int last) {
                detail::fit_block(lanes, kernel_at, xi, yi, src.x + start, src.y + start, src.volume + start,
                                  src.value + start, p_ref, first, last, acc);
            });
        });
    LinearFit2<Real> fit;
    double* const moments[detail::kFitMoments] = {&fit.m00, &fit.m01, &fit.m02, &fit.m11, &fit.m12,
                                                  &fit.m22, &fit.r0,  &fit.r1,  &fit.r2};
    for (std::size_t m = 0; m < detail::kFitMoments; ++m)
        for (std::size_t l = 0; l < L; ++l)
            *moments[m] += static_cast<double>(acc[m * L + l]);
    auto r = fit.solve();
    if (r.ok) r.value += p_ref;
    return r;
}

} // namespace granval::sph
