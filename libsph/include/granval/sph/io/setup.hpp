#pragma once
// Initial particles of a case: water on a square lattice, in hydrostatic equilibrium (density from the
// Tait equation at the hydrostatic pressure, mass = density x dx^Dim), and the tank walls as `wall_layers`
// layers of fixed particles below the floor and outside the side walls (corners filled).
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/base/particles.hpp"
#include "granval/sph/models/tait.hpp"
#include "granval/sph/solvers/parameters.hpp"

#include <algorithm>
#include <cmath>

namespace granval::sph {

/// The cell grid every solver of a tank case uses: the tank, its wall layers and one support around them,
/// and room above the walls (as high again, at least 0.1 m) for splashes; cells of one support.
template <int Dim, class Real>
[[nodiscard]] CellGrid<Dim, Real> tank_grid(const TankParameters& c, Real support) {
    static_assert(Dim == 2);
    const double margin = c.wall_layers * c.dx + 2.0 * static_cast<double>(support);
    return CellGrid<Dim, Real>(
        Vec<Dim, Real>{{static_cast<Real>(-margin), static_cast<Real>(-margin)}},
        Vec<Dim, Real>{{static_cast<Real>(c.length + margin),
                        static_cast<Real>(c.height + std::max(c.height, 0.1) + margin)}},
        support);
}

template <int Dim, class Real>
void build_particles(const TankParameters& c, const WaterParameters& water,
                     const TaitEquationOfState<Real>& eos, ParticleSet<Dim, Real>& fluid,
                     ParticleSet<Dim, Real>& wall) {
    static_assert(Dim == 2);
    fluid.name = "fluid";
    wall.name = "wall";
    const double dx = c.dx;
    const double volume = dx * dx;
    std::int64_t next_id = 0;
    for (const Block& b : water.blocks) {
        const auto nx = static_cast<std::int64_t>(std::floor((b.x1 - b.x0) / dx + 1e-9));
        const auto ny = static_cast<std::int64_t>(std::floor((b.y1 - b.y0) / dx + 1e-9));
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i) {
                const double x = b.x0 + (static_cast<double>(i) + 0.5) * dx;
                const double y = b.y0 + (static_cast<double>(j) + 0.5) * dx;
                // The free surface of the block holding this particle sets the hydrostatic depth.
                const double depth = b.y1 - y;
                const Real rho = eos.density(static_cast<Real>(water.density * c.gravity * depth));
                fluid.add(Vec<Dim, Real>{{static_cast<Real>(x), static_cast<Real>(y)}}, rho,
                          static_cast<Real>(static_cast<double>(rho) * volume), next_id++);
            }
    }
    // Walls: lattice points outside the fluid domain [0, L] x [0, H_wall], within `layers` spacings of it.
    const int layers = c.wall_layers;
    const auto nx = static_cast<std::int64_t>(std::llround(c.length / dx));
    const auto ny = static_cast<std::int64_t>(std::llround(c.height / dx));
    const Real rho0 = static_cast<Real>(water.density);
    for (std::int64_t j = -layers; j < ny; ++j)
        for (std::int64_t i = -layers; i < nx + layers; ++i) {
            const bool inside = i >= 0 && i < nx && j >= 0;
            if (inside) continue;
            const double x = (static_cast<double>(i) + 0.5) * c.length / static_cast<double>(nx);
            const double y = (static_cast<double>(j) + 0.5) * dx;
            wall.add(Vec<Dim, Real>{{static_cast<Real>(x), static_cast<Real>(y)}}, rho0,
                     static_cast<Real>(water.density * volume), next_id++);
        }
}

} // namespace granval::sph
