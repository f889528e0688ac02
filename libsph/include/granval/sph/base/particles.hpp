#pragma once
// Struct-of-arrays particle storage. One set per phase (fluid, wall, soil); every field is a
// contiguous array so pair loops stream through memory. Sets are kept sorted by cell (see neighbours.hpp),
// so `id` carries each particle's identity across reorderings.
#include "granval/sph/base/vec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace granval::sph {

/// Below these sizes OpenMP loops run serially: forking threads costs more than the work (element-wise
/// loops do a few flops per particle, pair loops a few hundred).
inline constexpr std::size_t kParallelThreshold = 4096;
inline constexpr std::size_t kParallelPairThreshold = 256;

/// Below this many particles the soil pair loops run serially: a 300-particle column ran 87x slower with 2
/// OpenMP threads on a loaded 2-core machine than with one (docs/benchmarks.md, "Figures behind constants").
inline constexpr std::size_t kSoilParallelThreshold = 2048;

template <int Dim, class Real>
struct ParticleSet {
    std::string name;
    std::array<std::vector<Real>, Dim> x; ///< m, position
    std::array<std::vector<Real>, Dim> v; ///< m/s, velocity (v_n between steps, v_{n+1/2} inside one;
                                          ///< WaterSolver's forces see a prediction of v_{n+1})
    std::array<std::vector<Real>, Dim> a; ///< m/s^2, acceleration
    std::vector<Real> rho;       ///< kg/m^3, density
    std::vector<Real> drho;      ///< kg/m^3/s, density rate
    std::vector<Real> p;         ///< Pa, pressure (from rho through the equation of state)
    std::vector<Real> m;         ///< kg, mass
    std::vector<std::int64_t> id;

    [[nodiscard]] std::size_t size() const { return id.size(); }

    [[nodiscard]] Vec<Dim, Real> position(std::size_t i) const {
        Vec<Dim, Real> r;
        for (int d = 0; d < Dim; ++d) r[d] = x[d][i];
        return r;
    }

    void add(const Vec<Dim, Real>& pos, Real density, Real mass, std::int64_t ident) {
        for (int d = 0; d < Dim; ++d) {
            x[d].push_back(pos[d]);
            v[d].push_back(0);
            a[d].push_back(0);
        }
        rho.push_back(density);
        drho.push_back(0);
        p.push_back(0);
        m.push_back(mass);
        id.push_back(ident);
    }

    /// Calls f(array) for every per-particle array, so reordering and I/O cannot forget a field.
    template <class F>
    void for_each_field(F&& f) {
        for (int d = 0; d < Dim; ++d) {
            f(x[d]);
            f(v[d]);
            f(a[d]);
        }
        f(rho);
        f(drho);
        f(p);
        f(m);
        f(id);
    }
};

/// The first particle of a set with a non-finite density, velocity or position, as text naming the field,
/// the particle (`label` id) and where it is; empty when all are finite. Solvers add their own fields.
template <int Dim, class Real>
[[nodiscard]] std::string find_non_finite_particle(const ParticleSet<Dim, Real>& s, const std::string& label) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char* field = nullptr;
        if (!std::isfinite(s.rho[i])) field = "density";
        for (int d = 0; d < Dim && !field; ++d) {
            if (!std::isfinite(s.v[d][i])) field = "velocity";
            else if (!std::isfinite(s.x[d][i])) field = "position";
        }
        if (field)
            return std::string(field) + " of " + label + " particle " + std::to_string(s.id[i]) + " near (" +
                   std::to_string(static_cast<double>(s.x[0][i])) + ", " + std::to_string(static_cast<double>(s.x[1][i])) +
                   ") m";
    }
    return {};
}

/// Largest |v| and |a| of a set (time-step criteria).
template <int Dim, class Real>
[[nodiscard]] std::pair<Real, Real> max_speed_and_acceleration(const ParticleSet<Dim, Real>& s) {
    Real vmax2 = 0, amax2 = 0;
    const std::size_t n = s.size();
#pragma omp parallel for reduction(max : vmax2, amax2) schedule(static) if (n > kParallelThreshold)
    for (std::size_t i = 0; i < n; ++i) {
        Real v2 = 0, a2 = 0;
        for (int d = 0; d < Dim; ++d) {
            v2 += s.v[d][i] * s.v[d][i];
            a2 += s.a[d][i] * s.a[d][i];
        }
        vmax2 = std::max(vmax2, v2);
        amax2 = std::max(amax2, a2);
    }
    return {std::sqrt(vmax2), std::sqrt(amax2)};
}

/// Kinetic energy sum m v^2 / 2 (J, J/m in 2D) and the largest speed (m/s) of a set, in double.
template <int Dim, class Real>
[[nodiscard]] std::pair<double, double> kinetic_energy_and_max_speed(const ParticleSet<Dim, Real>& s) {
    double ke = 0.0, vmax = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        double v2 = 0.0;
        for (int d = 0; d < Dim; ++d) v2 += static_cast<double>(s.v[d][i]) * static_cast<double>(s.v[d][i]);
        ke += 0.5 * static_cast<double>(s.m[i]) * v2;
        vmax = std::max(vmax, std::sqrt(v2));
    }
    return {ke, vmax};
}

} // namespace granval::sph
