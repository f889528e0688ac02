#pragma once
// The per-particle state of the soil skeleton (stress, plastic strain, dilatancy state) and how it follows
// the particles when the cell list reorders them (soil_solver.hpp).
#include "granval/sph/models/stress.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granval::sph {

/// Per-particle soil state that travels with the particles when the set is reordered. The fields are listed
/// once, in append(), for_each_array() and for_each_scalar(), which initialisation, reordering, checkpoint
/// save and restore use, so that a new state variable is not forgotten by one of them.
template <class Real>
struct SoilState {
    std::vector<SymTensor<2, Real>> stress; ///< Pa, tension positive
    std::vector<Real> plastic_strain;       ///< accumulated plastic shear strain sqrt(J2(eps_p)), -
    std::vector<Real> solid_fraction;       ///< phi_s, the dilatancy state (constant for a fixed psi)

    [[nodiscard]] std::size_t size() const { return stress.size(); }

    void append(const SymTensor<2, Real>& sigma, Real eps_p, Real phi_s) {
        stress.push_back(sigma);
        plastic_strain.push_back(eps_p);
        solid_fraction.push_back(phi_s);
    }

    void resize(std::size_t n) {
        for_each_array([n](auto& a) { a.resize(n); });
    }

    /// f(array) for each per-particle array.
    template <class F>
    void for_each_array(F&& f) {
        f(stress);
        f(plastic_strain);
        f(solid_fraction);
    }

    /// f(name, component) for each scalar component, named as checkpoints store it; component(i) is a
    /// reference to particle i's value (const when the state is).
    template <class Self, class F>
    static void for_each_scalar(Self& s, F&& f) {
        f("soil_stress_xx", [&s](std::size_t i) -> auto& { return s.stress[i].xx; });
        f("soil_stress_yy", [&s](std::size_t i) -> auto& { return s.stress[i].yy; });
        f("soil_stress_zz", [&s](std::size_t i) -> auto& { return s.stress[i].zz; });
        f("soil_stress_xy", [&s](std::size_t i) -> auto& { return s.stress[i].xy; });
        f("soil_plastic_strain", [&s](std::size_t i) -> auto& { return s.plastic_strain[i]; });
        f("soil_solid_fraction", [&s](std::size_t i) -> auto& { return s.solid_fraction[i]; });
    }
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
