#pragma once
// The excess pore pressure of a submerged column (docs/models.md sec. 6, "Excess pore pressure"): the water's pressure minus that of clear
// water at rest at the same depth, its statistics over the water inside the granular mass, and its Shepard
// interpolation at a probe point. Diagnostics: TwoFluidSolver's state is read, never changed.
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace granval::sph {

/// Pore-pressure statistics of the water inside the granular mass (diagnostics).
struct PorePressureSummary {
    double excess_min = 0, excess_max = 0, excess_mean = 0; ///< Pa
    double fluid_fraction_mean = 1;                         ///< -
    double packing_median = 0; ///< median over the soil particles of the packing rho_k / rho~_s, -
    std::size_t particles = 0; ///< water particles counted as inside
};

/// Clear water at rest: rho~_0 g (level - y) at height y (Pa).
template <class Real>
struct ClearWater {
    Real density, gravity, level; ///< kg/m^3, m/s^2, m

    [[nodiscard]] Real pressure(Real y) const { return density * gravity * (level - y); }
    /// p - rho~_0 g (level - y) of water particle i (Pa).
    template <int Dim>
    [[nodiscard]] Real excess(const ParticleSet<Dim, Real>& water, std::size_t i) const {
        return water.p[i] - pressure(water.x[1][i]);
    }
};

/// Statistics over the water particles inside the granular mass, where the solid fraction 1 - phi_l is at
/// least `inside`, and the median packing rho_k / grain_density of the soil particles.
template <int Dim, class Real>
[[nodiscard]] PorePressureSummary
summarise_pore_pressure(const ParticleSet<Dim, Real>& water, const std::vector<Real>& phi_l, Real inside,
                        const ClearWater<Real>& clear, const ParticleSet<Dim, Real>& soil,
                        Real grain_density) {
    PorePressureSummary s;
    double sum_p = 0, sum_phi = 0;
    for (std::size_t i = 0; i < water.size(); ++i) {
        if (Real(1) - phi_l[i] < inside) continue;
        const double pe = static_cast<double>(clear.excess(water, i));
        if (s.particles == 0) s.excess_min = s.excess_max = pe;
        s.excess_min = std::min(s.excess_min, pe);
        s.excess_max = std::max(s.excess_max, pe);
        sum_p += pe;
        sum_phi += static_cast<double>(phi_l[i]);
        ++s.particles;
    }
    if (s.particles > 0) {
        s.excess_mean = sum_p / static_cast<double>(s.particles);
        s.fluid_fraction_mean = sum_phi / static_cast<double>(s.particles);
    }
    // The bulk's compaction or dilation: the spreading column's thinned edges move the mean phi_l of the
    // water inside the mass the other way, the median packing of the grains is robust to them.
    std::vector<double> packing(soil.size());
    for (std::size_t k = 0; k < packing.size(); ++k)
        packing[k] = static_cast<double>(soil.rho[k] / grain_density);
    if (!packing.empty()) {
        const auto mid = packing.begin() + static_cast<std::ptrdiff_t>(packing.size() / 2);
        std::nth_element(packing.begin(), mid, packing.end());
        s.packing_median = *mid;
    }
    return s;
}

/// Shepard interpolation of the water's excess pore pressure at (px, py) (NaN where no water is near).
template <int Dim, class Real, class Kernel>
[[nodiscard]] double excess_pressure_at(double px, double py, const ParticleSet<Dim, Real>& water,
                                        const CellList<Dim, Real>& cells, const Kernel& kernel,
                                        const ClearWater<Real>& clear) {
    const Vec<Dim, Real> p{{static_cast<Real>(px), static_cast<Real>(py)}};
    double sw = 0.0, swp = 0.0;
    cells.for_each_range(p, [&](std::size_t b, std::size_t e) {
        for (std::size_t j = b; j < e; ++j) {
            const double dx = px - static_cast<double>(water.x[0][j]),
                         dy = py - static_cast<double>(water.x[1][j]);
            const double w = static_cast<double>(kernel.W(static_cast<Real>(std::sqrt(dx * dx + dy * dy)))) *
                             static_cast<double>(water.m[j] / water.rho[j]);
            sw += w;
            swp += w * static_cast<double>(clear.excess(water, j));
        }
    });
    return sw > 0.0 ? swp / sw : std::nan("");
}

} // namespace granval::sph
