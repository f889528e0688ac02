#pragma once
// Lane blocks: how the pair loops of libsph vectorise over the candidate ranges of a cell list
// (neighbours.hpp). A particle's candidates are 2 reach + 1 contiguous index ranges per source set. A
// `simd reduction` per range ends in a horizontal sum of its lanes through memory, and that was a third of
// the pair loops' time; instead every range is cut into blocks of kPairLanes candidates whose lanes add into
// one lane array per particle, summed once at the end. The last block of a range is masked (its lanes past
// the range read particles of the next range and add exact zeros). Block functions take their arrays as
// parameters, offset to the block's first candidate: read through a lambda's by-reference captures, GCC
// cannot prove them loop-invariant and gathers them lane by lane.
#include <algorithm>
#include <cstddef>
#include <type_traits>

namespace granval::sph::detail {

/// Lanes of a block: one 64-byte vector with AVX-512; otherwise one 32-byte vector, but never fewer than 8.
/// The water and soil of the two-fluid cases (cubic spline, h = 1.2 dx) have ranges of about 17 candidates:
/// on AVX2, 16-lane float blocks left a third of their lanes masked and doubled the lane arrays' horizontal
/// sums (8 lanes: two-fluid step 1.25x faster), while 4-lane double blocks cost more in per-block overhead
/// than they saved (1.2x slower than 8; docs/benchmarks.md, "Figures behind constants in the code").
#if defined(__AVX512F__)
inline constexpr std::size_t kVectorBytes = 64;
#else
inline constexpr std::size_t kVectorBytes = 32;
#endif
template <class Real>
inline constexpr std::size_t kPairLanes = std::max<std::size_t>(kVectorBytes / sizeof(Real), 8);

/// Calls block(lanes, start, first, last) for blocks of kPairLanes candidates covering [b, e) of a set of n
/// particles: lane l of a block is candidate start + l, active when first <= l < last. Blocks that would
/// read past the end of the set start earlier (first > 0); sets smaller than a block go one by one. The
/// active lanes are given as lane numbers (int), not candidate indices, so the mask is one 32-bit compare
/// per lane pair: with 64-bit indices it took four vector compares and a pack per block on AVX2.
template <class Real, class Block>
inline void for_each_block(std::size_t b, std::size_t e, std::size_t n, Block&& block) {
    constexpr std::size_t W = kPairLanes<Real>;
    if (n < W) {
        for (std::size_t j = b; j < e; ++j)
            block(std::integral_constant<int, 1>{}, j, 0, 1);
        return;
    }
    for (std::size_t lo = b; lo < e; lo += W) {
        const std::size_t start = std::min(lo, n - W);
        block(std::integral_constant<int, static_cast<int>(W)>{}, start, static_cast<int>(lo - start),
              static_cast<int>(std::min(e - start, W)));
    }
}

/// As for_each_block, for loops that also add into the candidates' own entries of a shared array (each pair
/// once, CellList::for_each_pair_once): block(full, lanes, start, first, last) with full = std::true_type
/// when every lane of the block is active, so that it may store unmasked, else std::false_type (the lanes
/// outside [first, last) may be another thread's particles: store only the active ones).
template <class Real, class Block>
inline void for_each_block_scattering(std::size_t b, std::size_t e, std::size_t n, Block&& block) {
    for_each_block<Real>(b, e, n, [&](auto lanes, std::size_t start, int first, int last) {
        if (first == 0 && last == decltype(lanes)::value)
            block(std::true_type{}, lanes, start, first, last);
        else
            block(std::false_type{}, lanes, start, first, last);
    });
}

} // namespace granval::sph::detail
