#pragma once
// Stormer-Verlet (kick-drift-kick) for WCSPH, with the density drifted like the positions:
//   v_{n+1/2} = v_n + dt/2 a_n
//   x_{n+1}   = x_n + dt v_{n+1/2}
//   rho_{n+1} = rho_n + dt drho(x_{n+1}, v_{n+1/2})
//   v_{n+1}   = v_{n+1/2} + dt/2 a(x_{n+1}, rho_{n+1})
// The acoustic subsystem (rho driven by v, v driven by p(rho)) is then integrated symplectically and is
// neutrally stable for omega dt < 2. Kicking rho together with v (or Heun/midpoint predictor-correctors)
// amplifies every acoustic mode each step (|G| > 1) and relies on artificial dissipation to survive.
// Leimkuhler & Reich (2004), Simulating Hamiltonian Dynamics, Sec. 2.3; for SPH Monaghan (2005), Rep.
// Prog. Phys. 68, 1703, Sec. 8.
#include "granval/sph/particles.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace granval::sph {

template <int Dim, class Real>
struct KickDriftKick {
    static constexpr const char* name = "kick_drift_kick";

    /// v += dt_kick * a
    static void kick(ParticleSet<Dim, Real>& s, Real dt_kick) {
        const std::size_t n = s.size();
        for (int d = 0; d < Dim; ++d) {
            Real* v = s.v[d].data();
            const Real* a = s.a[d].data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
            for (std::size_t i = 0; i < n; ++i)
                v[i] += dt_kick * a[i];
        }
    }

    /// x += dt * v
    static void drift_positions(ParticleSet<Dim, Real>& s, Real dt) {
        const std::size_t n = s.size();
        for (int d = 0; d < Dim; ++d) {
            Real* x = s.x[d].data();
            const Real* v = s.v[d].data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
            for (std::size_t i = 0; i < n; ++i)
                x[i] += dt * v[i];
        }
    }

    /// rho += dt * drho
    static void drift_density(ParticleSet<Dim, Real>& s, Real dt) {
        const std::size_t n = s.size();
        Real* rho = s.rho.data();
        const Real* drho = s.drho.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i)
            rho[i] += dt * drho[i];
    }
};

/// Damped settling (dynamic relaxation) from t = -duration to t = 0: `step(max_dt)` advances the solver (and
/// `time`) and returns the step taken; after each step the velocities of every set in `sets` are multiplied
/// by exp(-dt / tau), tau = duration / 20; at the end they are zeroed and the clock reads 0.
template <int Dim, class Real, class Step>
void damped_relaxation(double duration, double& time, std::initializer_list<ParticleSet<Dim, Real>*> sets,
                       Step&& step) {
    if (!(duration > 0.0)) return;
    time = -duration;
    const double tau = duration / 20.0;
    while (time < -1e-12 * duration) {
        const Real dt = step(static_cast<Real>(-time));
        const Real damp = static_cast<Real>(std::exp(-static_cast<double>(dt) / tau));
        for (ParticleSet<Dim, Real>* set : sets)
            for (int d = 0; d < Dim; ++d)
                for (Real& v : set->v[d])
                    v *= damp;
    }
    for (ParticleSet<Dim, Real>* set : sets)
        for (int d = 0; d < Dim; ++d)
            std::fill(set->v[d].begin(), set->v[d].end(), Real(0));
    time = 0.0;
}

} // namespace granval::sph
