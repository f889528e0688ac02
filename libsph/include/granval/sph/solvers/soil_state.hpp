#pragma once
// The per-particle state of the soil skeleton (stress, plastic strain, dilatancy state) and how it follows
// the particles when the cell list reorders them (soil_solver.hpp).
#include "granval/sph/models/stress.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granval::sph {

/// Per-particle soil state that travels with the particles when the set is reordered.
template <class Real>
struct SoilState {
    std::vector<SymTensor<2, Real>> stress; ///< Pa, tension positive
    std::vector<Real> plastic_strain;       ///< accumulated plastic shear strain sqrt(J2(eps_p)), -
    std::vector<Real> solid_fraction;       ///< phi_s, the dilatancy state (constant for a fixed psi)
};

/// For each particle of the new order (ids `after`), its index in the old order (ids `before`); the same
/// set of ids, each once.
[[nodiscard]] inline std::vector<std::size_t> old_index_by_id(const std::vector<std::int64_t>& before,
                                                              const std::vector<std::int64_t>& after) {
    if (before.empty()) return {};
    std::vector<std::size_t> slot(static_cast<std::size_t>(*std::max_element(before.begin(), before.end())) +
                                  1);
    for (std::size_t k = 0; k < before.size(); ++k)
        slot[static_cast<std::size_t>(before[k])] = k;
    std::vector<std::size_t> from(after.size());
    for (std::size_t i = 0; i < after.size(); ++i)
        from[i] = slot[static_cast<std::size_t>(after[i])];
    return from;
}

/// v reordered: element i of the result is v[from[i]].
template <class T>
[[nodiscard]] std::vector<T> gathered(const std::vector<T>& v, const std::vector<std::size_t>& from) {
    std::vector<T> out(from.size());
    for (std::size_t i = 0; i < from.size(); ++i)
        out[i] = v[from[i]];
    return out;
}

} // namespace granval::sph
