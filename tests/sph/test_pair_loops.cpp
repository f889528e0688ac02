// The water's pair loops (wcsph.hpp), which evaluate each fluid pair once and add it to both particles, and
// the soil's momentum (soil_operators.hpp, which gathers), against a direct O(n^2) sum of the formulas their
// comments state, and independent of the thread count.
#include "granval/sph/base/kernels.hpp"
#include "granval/sph/base/neighbours.hpp"
#include "granval/sph/operators/soil_operators.hpp"
#include "granval/sph/operators/wcsph.hpp"

#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>
#include <vector>

using namespace granval::sph;

namespace {

/// A jittered lattice of fluid particles (spacing dx, random velocities, densities and pressures) over a
/// floor and a left wall of wall particles, and everything the two loops take.
template <class Real>
struct PairLoopFixture {
    static constexpr double dx = 0.01;
    CubicSpline<2, Real> kernel{Real(1.2 * dx)};
    WcsphParameters<Real> par;
    Vec<2, Real> gravity{{Real(0.3), Real(-9.81)}};
    ParticleSet<2, Real> fluid, wall;
    CellGrid<2, Real> grid;
    CellList<2, Real> fluid_cells, wall_cells;
    std::vector<Real> f0, f1, f2, wf1, scale, delta, P, inv, wP, winv;

    /// rows x cols fluid particles (the default: 720, above the loops' parallel threshold).
    explicit PairLoopFixture(int rows = 30, int cols = 24) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        par.eos = TaitEquationOfState<Real>{Real(1000), Real(30), Real(7)};
        par.dynamic_viscosity = Real(1e-3);
        par.artificial_viscosity = Real(0.1);
        par.wall_repulsion = WallRepulsion<Real>{Real(5), Real(dx)};
        fluid.name = "water";
        wall.name = "wall";
        std::int64_t id = 0;
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c) {
                const Vec<2, Real> p{
                    {Real((c + 0.5 + 0.2 * u(rng)) * dx), Real((r + 0.5 + 0.2 * u(rng)) * dx)}};
                fluid.add(p, Real(1000 * (1 + 0.01 * u(rng))), Real(0.1), id++);
                fluid.v[0].back() = Real(0.3 * u(rng));
                fluid.v[1].back() = Real(0.3 * u(rng));
                fluid.p.back() = Real(500 * (1 + u(rng)));
            }
        for (int layer = 1; layer <= 3; ++layer) {
            for (int c = -3; c < cols; ++c)
                wall.add(Vec<2, Real>{{Real((c + 0.5) * dx), Real((0.5 - layer) * dx)}}, Real(1000),
                         Real(0.1), id++);
            for (int r = 0; r < rows; ++r)
                wall.add(Vec<2, Real>{{Real((0.5 - layer) * dx), Real((r + 0.5) * dx)}}, Real(1000),
                         Real(0.1), id++);
        }
        for (std::size_t w = 0; w < wall.size(); ++w) {
            wall.v[0][w] = Real(0.05 * u(rng));
            wall.p[w] = Real(400 * (1 + u(rng)));
        }
        grid = CellGrid<2, Real>(Vec<2, Real>{{Real(-0.05), Real(-0.05)}},
                                 Vec<2, Real>{{Real(0.3), Real(0.4)}}, Real(2) * kernel.h);
        fluid_cells.build(grid, fluid);
        wall_cells.build(grid, wall);
        for (std::size_t i = 0; i < fluid.size(); ++i) {
            f0.push_back(fluid.rho[i] * Real(1.1));
            f1.push_back(fluid.m[i] / fluid.rho[i]);
            f2.push_back(fluid.m[i] / fluid.rho[i] * Real(0.9));
            scale.push_back(fluid.rho[i]);
            delta.push_back(Real(0.5 + 0.5 * std::abs(u(rng))));
            inv.push_back(Real(1) / fluid.rho[i]);
            P.push_back(fluid.p[i] * inv.back() * inv.back());
        }
        for (std::size_t w = 0; w < wall.size(); ++w) {
            wf1.push_back(wall.m[w] / wall.rho[w]);
            winv.push_back(Real(1) / wall.rho[w]);
            wP.push_back(wall.p[w] * winv.back() * winv.back());
        }
    }

    detail::PairSource<Real> density_fluid() const {
        return {fluid.x[0].data(), fluid.x[1].data(), fluid.v[0].data(), fluid.v[1].data(),
                f0.data(),         f1.data(),         f2.data()};
    }
    detail::PairSource<Real> density_wall() const {
        return {wall.x[0].data(), wall.x[1].data(), wall.v[0].data(), wall.v[1].data(),
                nullptr,          wf1.data(),       nullptr};
    }
    detail::PairSource<Real> momentum_fluid() const {
        return {fluid.x[0].data(), fluid.x[1].data(), fluid.v[0].data(), fluid.v[1].data(),
                P.data(),          inv.data(),        fluid.m.data()};
    }
    detail::PairSource<Real> momentum_wall() const {
        return {wall.x[0].data(), wall.x[1].data(), wall.v[0].data(), wall.v[1].data(),
                wP.data(),        winv.data(),      wall.m.data()};
    }
    std::vector<Real> density(bool per_particle, Real delta_term) const {
        std::vector<Real> out(fluid.size());
        density_rate(kernel, par.eos, gravity, density_fluid(), fluid.size(), fluid_cells, density_wall(),
                     wall.size(), wall_cells, per_particle ? scale.data() : nullptr,
                     per_particle ? delta.data() : nullptr, delta_term, out.data());
        return out;
    }
    std::array<std::vector<Real>, 2> momentum() const {
        std::array<std::vector<Real>, 2> out{std::vector<Real>(fluid.size()),
                                             std::vector<Real>(fluid.size())};
        momentum_rate(kernel, par, gravity, momentum_fluid(), fluid.size(), fluid_cells, momentum_wall(),
                      wall.size(), wall_cells, out[0].data(), out[1].data());
        return out;
    }
};

/// drho_i of density_rate's comment, summed directly over every particle.
template <class Real>
double direct_density(const PairLoopFixture<Real>& f, std::size_t i, bool per_particle, double delta_term) {
    const double c0 = f.par.eos.sound_speed, hydro = f.par.eos.reference_density / (c0 * c0);
    const double delta_i = per_particle ? f.delta[i] : delta_term;
    double sum = 0;
    for (std::size_t j = 0; j < f.fluid.size(); ++j) {
        if (j == i) continue;
        const double dx = f.fluid.x[0][i] - f.fluid.x[0][j], dy = f.fluid.x[1][i] - f.fluid.x[1][j];
        const double F = f.kernel.F(static_cast<Real>(std::sqrt(dx * dx + dy * dy)));
        const double vr = (f.fluid.v[0][i] - f.fluid.v[0][j]) * dx + (f.fluid.v[1][i] - f.fluid.v[1][j]) * dy;
        const double rho_h = -hydro * (f.gravity[0] * dx + f.gravity[1] * dy);
        sum += (f.f1[j] * vr - delta_i * f.f2[j] * (f.f0[j] - f.f0[i] - rho_h)) * F;
    }
    for (std::size_t w = 0; w < f.wall.size(); ++w) {
        const double dx = f.fluid.x[0][i] - f.wall.x[0][w], dy = f.fluid.x[1][i] - f.wall.x[1][w];
        const double F = f.kernel.F(static_cast<Real>(std::sqrt(dx * dx + dy * dy)));
        sum += f.wf1[w] *
               ((f.fluid.v[0][i] - f.wall.v[0][w]) * dx + (f.fluid.v[1][i] - f.wall.v[1][w]) * dy) * F;
    }
    return per_particle ? f.scale[i] * sum : sum;
}

/// a_i of momentum_rate's comment (wcsph.hpp header), summed directly over every particle.
template <class Real>
std::array<double, 2> direct_acceleration(const PairLoopFixture<Real>& f, std::size_t i) {
    const double h = f.kernel.h, eta2 = 0.01 * h * h, mu = f.par.dynamic_viscosity;
    const double alpha_c0_h = f.par.artificial_viscosity * f.par.eos.sound_speed * h;
    std::array<double, 2> a{f.gravity[0], f.gravity[1]};
    auto add = [&](const ParticleSet<2, Real>& s, const std::vector<Real>& P, const std::vector<Real>& inv,
                   std::size_t j, bool repel) {
        const double dx = f.fluid.x[0][i] - s.x[0][j], dy = f.fluid.x[1][i] - s.x[1][j],
                     r2 = dx * dx + dy * dy;
        const double F = f.kernel.F(static_cast<Real>(std::sqrt(r2)));
        const double vx = f.fluid.v[0][i] - s.v[0][j], vy = f.fluid.v[1][i] - s.v[1][j];
        const double vr = std::min(0.0, vx * dx + vy * dy);
        const double rho_ij = 2.0 / (f.inv[i] + inv[j]);
        const double Pi_ij = -alpha_c0_h * vr / ((r2 + eta2) * rho_ij);
        const double coef = f.P[i] + P[j] + Pi_ij;
        const double visc = 2 * mu * f.inv[i] * inv[j] * r2 / (r2 + eta2);
        a[0] += s.m[j] * F * (visc * vx - coef * dx);
        a[1] += s.m[j] * F * (visc * vy - coef * dy);
        if (repel) {
            const double rep = f.par.wall_repulsion.factor(static_cast<Real>(1.0 / (r2 + eta2)));
            a[0] += rep * dx;
            a[1] += rep * dy;
        }
    };
    for (std::size_t j = 0; j < f.fluid.size(); ++j)
        if (j != i) add(f.fluid, f.P, f.inv, j, false);
    for (std::size_t w = 0; w < f.wall.size(); ++w)
        add(f.wall, f.wP, f.winv, w, true);
    return a;
}

/// Largest |x| of a field: the scale of its round-off.
double magnitude(const std::vector<double>& v) {
    double m = 0;
    for (const double x : v)
        m = std::max(m, std::abs(x));
    return m;
}

/// A jittered lattice of soil particles with random velocities, densities, stresses sigma/rho^2 and
/// artificial stresses, over a floor and a left wall whose floor particles are flagged; rows x cols soil
/// particles (the default: 2 400, above kSoilParallelThreshold).
template <class Real>
struct SoilLoopFixture {
    static constexpr double dx = 0.005;
    CubicSpline<2, Real> kernel{Real(1.2 * dx)};
    SoilMomentumParameters<Real> par{Real(0.1), Real(120), Real(0)};
    ParticleSet<2, Real> soil, wall;
    CellGrid<2, Real> grid;
    CellList<2, Real> soil_cells, wall_cells;
    std::array<std::vector<Real>, 6> S, WS; ///< sxx, syy, sxy, rxx, ryy, rxy (walls: R = 0)
    std::vector<Real> on_floor;

    explicit SoilLoopFixture(int rows = 50, int cols = 48) {
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        par.w_dx = kernel.W(Real(dx));
        std::int64_t id = 0;
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c) {
                const Vec<2, Real> p{
                    {Real((c + 0.5 + 0.2 * u(rng)) * dx), Real((r + 0.5 + 0.2 * u(rng)) * dx)}};
                soil.add(p, Real(1500 * (1 + 0.05 * u(rng))), Real(0.0375), id++);
                soil.v[0].back() = Real(0.3 * u(rng));
                soil.v[1].back() = Real(0.3 * u(rng));
            }
        for (int layer = 1; layer <= 3; ++layer) {
            for (int c = -3; c < cols; ++c)
                wall.add(Vec<2, Real>{{Real((c + 0.5) * dx), Real((0.5 - layer) * dx)}}, Real(1500),
                         Real(0.0375), id++);
            for (int r = 0; r < rows; ++r)
                wall.add(Vec<2, Real>{{Real((0.5 - layer) * dx), Real((r + 0.5) * dx)}}, Real(1500),
                         Real(0.0375), id++);
        }
        for (std::size_t w = 0; w < wall.size(); ++w)
            wall.v[0][w] = Real(0.05 * u(rng));
        grid = CellGrid<2, Real>(Vec<2, Real>{{Real(-0.03), Real(-0.03)}},
                                 Vec<2, Real>{{Real(0.3), Real(0.3)}}, Real(2) * kernel.h);
        soil_cells.build(grid, soil);
        wall_cells.build(grid, wall);
        for (std::size_t i = 0; i < soil.size(); ++i) {
            const double inv2 = 1.0 / (double(soil.rho[i]) * double(soil.rho[i]));
            S[0].push_back(Real(-2000 * (1 + 0.5 * u(rng)) * inv2));
            S[1].push_back(Real(-3000 * (1 + 0.5 * u(rng)) * inv2));
            S[2].push_back(Real(800 * u(rng) * inv2));
            for (int k = 3; k < 6; ++k)
                S[k].push_back(Real(100 * u(rng) * inv2));
        }
        for (std::size_t w = 0; w < wall.size(); ++w) {
            const double inv2 = 1.0 / (1500.0 * 1500.0);
            WS[0].push_back(Real(-2500 * (1 + 0.5 * u(rng)) * inv2));
            WS[1].push_back(Real(-3500 * (1 + 0.5 * u(rng)) * inv2));
            WS[2].push_back(Real(500 * u(rng) * inv2));
            for (int k = 3; k < 6; ++k)
                WS[k].push_back(Real(0));
            on_floor.push_back(wall.x[1][w] < 0 && wall.x[0][w] > 0 ? Real(1) : Real(0));
        }
    }

    static SoilStressSource<Real> source(const ParticleSet<2, Real>& set,
                                         const std::array<std::vector<Real>, 6>& s) {
        return {set.x[0].data(), set.x[1].data(), set.v[0].data(), set.v[1].data(),
                set.m.data(),    set.rho.data(),  s[0].data(),     s[1].data(),
                s[2].data(),     s[3].data(),     s[4].data(),     s[5].data()};
    }
    /// ax, ay, floor_x, floor_y of soil_momentum_rate.
    std::array<std::vector<Real>, 4> momentum() const {
        std::array<std::vector<Real>, 4> out;
        for (auto& o : out)
            o.assign(soil.size(), Real(-7)); // overwritten, not added to
        soil_momentum_rate(kernel, par, source(soil, S), soil.size(), soil_cells, source(wall, WS),
                           wall.size(), on_floor.data(), wall_cells, out[0].data(), out[1].data(),
                           out[2].data(), out[3].data());
        return out;
    }
};

/// The soil momentum's pair sum of soil_operators.hpp's header, and the floor's share, summed directly.
template <class Real>
std::array<double, 4> direct_soil_momentum(const SoilLoopFixture<Real>& f, std::size_t i) {
    const double h = f.kernel.h, eta2 = 0.01 * h * h,
                 alpha_c_h = f.par.artificial_viscosity * f.par.wave_speed * h;
    std::array<double, 4> a{0, 0, 0, 0};
    auto add = [&](const ParticleSet<2, Real>& s, const std::array<std::vector<Real>, 6>& S, std::size_t j,
                   double floor) {
        const double dx = f.soil.x[0][i] - s.x[0][j], dy = f.soil.x[1][i] - s.x[1][j], r2 = dx * dx + dy * dy;
        const double r = std::sqrt(r2);
        const double F = f.kernel.F(static_cast<Real>(r));
        const double vr = (f.soil.v[0][i] - s.v[0][j]) * dx + (f.soil.v[1][i] - s.v[1][j]) * dy;
        const double rho_ij = 0.5 * (f.soil.rho[i] + s.rho[j]);
        const double Pi = vr < 0 ? -alpha_c_h * vr / ((r2 + eta2) * rho_ij) : 0.0;
        const double fn = std::pow(f.kernel.W(static_cast<Real>(r)) / f.par.w_dx, 4);
        const double txx = f.S[0][i] + S[0][j] + fn * (f.S[3][i] + S[3][j]) - Pi;
        const double tyy = f.S[1][i] + S[1][j] + fn * (f.S[4][i] + S[4][j]) - Pi;
        const double txy = f.S[2][i] + S[2][j] + fn * (f.S[5][i] + S[5][j]);
        const double fx = s.m[j] * (txx * dx + txy * dy) * F, fy = s.m[j] * (txy * dx + tyy * dy) * F;
        a[0] += fx;
        a[1] += fy;
        a[2] += floor * fx;
        a[3] += floor * fy;
    };
    for (std::size_t j = 0; j < f.soil.size(); ++j)
        if (j != i) add(f.soil, f.S, j, 0.0);
    for (std::size_t w = 0; w < f.wall.size(); ++w)
        add(f.wall, f.WS, w, f.on_floor[w]);
    return a;
}

/// The total momentum sum_i m_i a_i of a set whose accelerations come from its own pairs only: zero to
/// round-off (relative to sum_i m_i |a_i|) when every pair's terms are equal and opposite.
template <class Real>
void expect_momentum_conserved(const std::vector<Real>& m, const std::vector<Real>& ax,
                               const std::vector<Real>& ay) {
    double px = 0, py = 0, scale = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
        px += m[i] * ax[i];
        py += m[i] * ay[i];
        scale += m[i] * (std::abs(ax[i]) + std::abs(ay[i]));
    }
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(std::abs(px), 1e-13 * scale);
    EXPECT_LT(std::abs(py), 1e-13 * scale);
}

} // namespace

TEST(WaterPairLoops, DensityRateMatchesADirectSumOfItsFormula) {
    for (const auto& f :
         {PairLoopFixture<double>{}, PairLoopFixture<double>{2, 3}}) // 720, and 6 < one lane block
        for (const bool per_particle : {false, true}) {
            const std::vector<double> got = f.density(per_particle, 0.02);
            std::vector<double> want(got.size());
            for (std::size_t i = 0; i < got.size(); ++i)
                want[i] = direct_density(f, i, per_particle, 0.02);
            const double tol = 1e-11 * magnitude(want);
            ASSERT_GT(magnitude(want), 0.0);
            for (std::size_t i = 0; i < got.size(); ++i)
                ASSERT_NEAR(got[i], want[i], tol)
                    << "particle " << i << (per_particle ? " (per-particle delta)" : "");
        }
}

TEST(WaterPairLoops, AccelerationMatchesADirectSumOfItsFormula) {
    for (const auto& f :
         {PairLoopFixture<double>{}, PairLoopFixture<double>{2, 3}}) { // 720, and 6 < one lane block
        const auto got = f.momentum();
        std::array<std::vector<double>, 2> want{std::vector<double>(f.fluid.size()),
                                                std::vector<double>(f.fluid.size())};
        for (std::size_t i = 0; i < f.fluid.size(); ++i) {
            const auto a = direct_acceleration(f, i);
            want[0][i] = a[0];
            want[1][i] = a[1];
        }
        for (int d = 0; d < 2; ++d) {
            const double tol = 1e-11 * magnitude(want[d]);
            for (std::size_t i = 0; i < f.fluid.size(); ++i)
                ASSERT_NEAR(got[d][i], want[d][i], tol) << "particle " << i << ", component " << d;
        }
    }
}

TEST(WaterPairLoops, FluidPairsConserveMomentumToRoundOff) {
    PairLoopFixture<double> f;
    f.gravity = Vec<2, double>{{0.0, 0.0}};
    f.wall = ParticleSet<2, double>{};
    f.wall.name = "wall";
    f.wall_cells.build(f.grid, f.wall);
    const auto a = f.momentum();
    expect_momentum_conserved(f.fluid.m, a[0], a[1]);
}

TEST(WaterPairLoops, GiveTheSameBitsOnAnyThreadCount) {
    const PairLoopFixture<float> f;
    ASSERT_GT(f.fluid.size(), kParallelPairThreshold); // the loops run in parallel
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto d1 = f.density(true, 0.02f), u1 = f.density(false, 0.02f);
    const auto m1 = f.momentum();
    omp_set_num_threads(3); // more threads than rows of one colour would leave idle, on any machine
    const auto d3 = f.density(true, 0.02f), u3 = f.density(false, 0.02f);
    const auto m3 = f.momentum();
    omp_set_num_threads(threads);
    EXPECT_EQ(d1, d3);
    EXPECT_EQ(u1, u3);
    EXPECT_EQ(m1[0], m3[0]);
    EXPECT_EQ(m1[1], m3[1]);
}

TEST(SoilPairLoops, MomentumMatchesADirectSumOfItsFormula) {
    for (const auto& f : {SoilLoopFixture<double>{}, SoilLoopFixture<double>{2, 3}}) { // 2 400, and 6
        const auto got = f.momentum();
        std::array<std::vector<double>, 4> want;
        for (auto& w : want)
            w.resize(f.soil.size());
        for (std::size_t i = 0; i < f.soil.size(); ++i) {
            const auto a = direct_soil_momentum(f, i);
            for (int d = 0; d < 4; ++d)
                want[d][i] = a[d];
        }
        for (int d = 0; d < 4; ++d) {
            ASSERT_GT(magnitude(want[d]), 0.0) << d;
            const double tol = 1e-11 * magnitude(want[d]);
            for (std::size_t i = 0; i < f.soil.size(); ++i)
                ASSERT_NEAR(got[d][i], want[d][i], tol) << "particle " << i << ", output " << d;
        }
    }
}

TEST(SoilPairLoops, SoilPairsConserveMomentumToRoundOff) {
    SoilLoopFixture<double> f;
    f.wall = ParticleSet<2, double>{};
    f.wall_cells.build(f.grid, f.wall);
    const auto a = f.momentum();
    expect_momentum_conserved(f.soil.m, a[0], a[1]);
}

TEST(SoilPairLoops, MomentumGivesTheSameBitsOnAnyThreadCount) {
    const SoilLoopFixture<float> f;
    ASSERT_GT(f.soil.size(), kSoilParallelThreshold); // the loop runs in parallel
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto m1 = f.momentum();
    omp_set_num_threads(3);
    const auto m3 = f.momentum();
    omp_set_num_threads(threads);
    for (int d = 0; d < 4; ++d)
        EXPECT_EQ(m1[d], m3[d]) << d;
}
