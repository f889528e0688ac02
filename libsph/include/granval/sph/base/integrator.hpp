#pragma once
// Stormer-Verlet (kick-drift-kick) for WCSPH, with the density drifted like the positions:
//   v_{n+1/2} = v_n + dt/2 a_n
//   x_{n+1}   = x_n + dt v_{n+1/2}
//   rho_{n+1} = rho_n + dt drho(x_{n+1/2}, rho_{n+1/2}, v_{n+1/2})      (the drift's midpoint, see below)
//   v_{n+1}   = v_{n+1/2} + dt/2 a(x_{n+1}, rho_{n+1}, v*_{n+1}),  v*_{n+1} = v_{n+1/2} + dt/2 a_n
// The acoustic subsystem (rho driven by v, v driven by p(rho)) is then integrated symplectically and is
// neutrally stable for omega dt < 2. Kicking rho together with v (or Heun/midpoint predictor-correctors)
// amplifies every acoustic mode each step (|G| > 1) and relies on artificial dissipation to survive.
// Leimkuhler & Reich (2004), Simulating Hamiltonian Dynamics, Sec. 2.3; for SPH Monaghan (2005), Rep.
// Prog. Phys. 68, 1703, Sec. 8.
//
// WaterSolver evaluates two terms at other points than the plain scheme, each of which made it first order
// (measured on the dam break, docs/validation.md "Order in time"); SoilSolver and TwoFluidSolver do not, and
// stay first order (the same section):
//   - drho depends on the positions (through grad W) and, through the delta-SPH diffusion, on rho. With v
//     frozen over the drift, rho_{n+1} - rho_n is the integral of drho along the straight path from x_n to
//     x_{n+1}; taking drho at the end point x_{n+1} is a rectangle rule, first order. The midpoint rule is
//     second order: x_{n+1/2} = x_{n+1} - dt/2 v_{n+1/2}, and rho_{n+1/2} = rho_n + dt/2 drho_{n-1/2} from
//     the last step's rate (within O(dt^2) of rho at the midpoint, which is what second order needs). One
//     continuity pass, as before, with the cell list of x_{n+1}: a pair within the support at x_{n+1/2} but
//     in non-adjacent cells at x_{n+1} sits at q = 2 - O(v dt / h), where grad W vanishes to that order
//     squared (cubic spline) or cubed (Wendland C2). The wall particles' masses are those of the last
//     extrapolation (time n), an O(dt) lag on a field that varies by about 1 %. Extrapolating the diffusion's
//     rate from the last step halves its stability range, as for any two-step explicit method: hence
//     density_diffusion_limit (time_step.hpp).
//   - the viscous terms (artificial and laminar viscosity, the walls' ghost velocities) depend on v, and a
//     takes v_{n+1/2} where the end of the step has v_{n+1}: first order again. They see the prediction
//     v*_{n+1}, within O(dt^2) of v_{n+1}; the pressure term does not depend on v. With the viscous limit
//     binding (mu = 50-300 Pa s on the dam break) this is as stable as before.
// ShiftedField below evaluates a rate at such a shifted state without touching the rate loops.
#include "granval/sph/base/particles.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <vector>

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

/// While alive, `field` holds field + c * rate (element by element) and its old values wait in `scratch`; the
/// destructor swaps them back. The rate loops, which read the particle set's arrays, then evaluate at the
/// shifted state (the midpoint of a drift, a predicted velocity; header comment) at the cost of one pass over
/// the particles. Field is a scalar field (std::vector) or a vector field (std::array of them, one per
/// component); `field` and `rate` must have the same length and order, and `scratch` must be no other live
/// ShiftedField's. Nothing inside the scope may reorder or resize the set (a CellList::build would permute
/// the shifted buffers and the destructor would bring back the unpermuted ones).
template <class Field>
class ShiftedField {
public:
    ShiftedField(Field& field, const Field& rate, double c, Field& scratch)
        : field_(field), scratch_(scratch) {
        assert(&field != &scratch && &rate != &scratch);
        if constexpr (requires { field.data()[0] + 0.0; })
            shift(field, rate, c, scratch);
        else
            for (std::size_t d = 0; d < field.size(); ++d)
                shift(field[d], rate[d], c, scratch[d]);
        std::swap(field_, scratch_);
    }
    ~ShiftedField() { std::swap(field_, scratch_); }
    ShiftedField(const ShiftedField&) = delete;
    ShiftedField& operator=(const ShiftedField&) = delete;

private:
    template <class Real>
    static void shift(const std::vector<Real>& field, const std::vector<Real>& rate, double scale,
                      std::vector<Real>& out) {
        assert(rate.size() == field.size());
        const Real c = static_cast<Real>(scale);
        const std::size_t n = field.size();
        out.resize(n);
        const Real* f = field.data();
        const Real* r = rate.data();
        Real* o = out.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::size_t i = 0; i < n; ++i)
            o[i] = f[i] + c * r[i];
    }

    Field& field_;
    Field& scratch_;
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
