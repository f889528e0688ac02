#pragma once
// SPH smoothing kernels as value types: each knows its smoothing length h, its support radius and its
// normalisation for the dimension. W(r) and the scalar F(r) with grad W = F(r) * r_vec (r_vec = x_i - x_j),
// so pair loops never divide by r.
#include <algorithm>
#include <numbers>

namespace granval::sph {

/// Wendland C2 kernel, support 2h. Wendland (1995), Adv. Comput. Math. 4, 389; normalisation as in
/// Dehnen & Aly (2012), MNRAS 425, 1068, Table 1: 2D 7/(4 pi h^2), 3D 21/(16 pi h^3) for q = r/h in [0, 2].
template <int Dim, class Real>
struct WendlandC2 {
    static constexpr const char* name = "wendland_c2";
    Real h;

    [[nodiscard]] constexpr Real support() const { return Real(2) * h; }
    [[nodiscard]] constexpr Real sigma() const {
        if constexpr (Dim == 2) return Real(7) / (Real(4) * std::numbers::pi_v<Real> * h * h);
        else return Real(21) / (Real(16) * std::numbers::pi_v<Real> * h * h * h);
    }
    static_assert(Dim == 2 || Dim == 3, "Wendland C2 (psi_3,1) is defined here for 2D and 3D");
    [[nodiscard]] constexpr Real W(Real r) const {
        const Real q = r / h;
        const Real a = std::max(Real(0), Real(1) - Real(0.5) * q);
        return sigma() * a * a * a * a * (Real(2) * q + Real(1));
    }
    /// F(r) = (dW/dr) / r, so grad_i W_ij = F(r_ij) (x_i - x_j). Branch-free (zero beyond the support by the
    /// clamp), so pair loops vectorise over candidate ranges without masks.
    [[nodiscard]] constexpr Real F(Real r) const {
        const Real q = r / h;
        const Real a = std::max(Real(0), Real(1) - Real(0.5) * q);
        return sigma() * Real(-5) * a * a * a / (h * h);
    }
    /// W and F with 1/h and the normalisations taken out of the pair loop: the same functions without their
    /// divisions, equal to W and F to rounding. Pair loops evaluate them for every candidate (the divisions
    /// were the slowest instructions there) and should take the evaluator by value: a block loop that read
    /// it through a reference did not vectorise (GCC: "no vectype" for the loads of its fields).
    struct Evaluator {
        Real inv_h, w_coefficient, f_coefficient;
        [[nodiscard]] constexpr Real W(Real r) const {
            const Real q = r * inv_h;
            const Real a = std::max(Real(0), Real(1) - Real(0.5) * q);
            return w_coefficient * ((a * a) * (a * a)) * (Real(2) * q + Real(1));
        }
        [[nodiscard]] constexpr Real F(Real r) const {
            const Real a = std::max(Real(0), Real(1) - Real(0.5) * (r * inv_h));
            return f_coefficient * (a * a * a);
        }
    };
    [[nodiscard]] constexpr Evaluator evaluator() const {
        return {Real(1) / h, sigma(), sigma() * Real(-5) / (h * h)};
    }
};

/// Cubic B-spline (M4) kernel, support 2h. Monaghan & Lattanzio (1985), A&A 149, 135:
/// normalisation 2D 10/(7 pi h^2), 3D 1/(pi h^3).
template <int Dim, class Real>
struct CubicSpline {
    static constexpr const char* name = "cubic_spline";
    static_assert(Dim == 2 || Dim == 3);
    Real h;

    [[nodiscard]] constexpr Real support() const { return Real(2) * h; }
    [[nodiscard]] constexpr Real sigma() const {
        if constexpr (Dim == 2) return Real(10) / (Real(7) * std::numbers::pi_v<Real> * h * h);
        else return Real(1) / (std::numbers::pi_v<Real> * h * h * h);
    }
    [[nodiscard]] constexpr Real W(Real r) const {
        const Real q = r / h;
        const Real b = std::max(Real(0), Real(2) - q);
        const Real inner = sigma() * (Real(1) - Real(1.5) * q * q + Real(0.75) * q * q * q);
        return q < Real(1) ? inner : sigma() * Real(0.25) * b * b * b;
    }
    /// Branch-free like WendlandC2::F (selects, not jumps).
    [[nodiscard]] constexpr Real F(Real r) const {
        const Real q = r / h;
        const Real b = std::max(Real(0), Real(2) - q);
        const Real inner = sigma() * (Real(-3) + Real(2.25) * q) / (h * h);
        const Real outer = sigma() * Real(-0.75) * b * b / (std::max(q, Real(1)) * h * h);
        return q < Real(1) ? inner : outer;
    }
    /// W and F without divisions but the one F needs beyond q = 1 (WendlandC2::Evaluator says why).
    struct Evaluator {
        Real inv_h, w_coefficient, f_coefficient;
        [[nodiscard]] constexpr Real W(Real r) const {
            const Real q = r * inv_h;
            const Real b = std::max(Real(0), Real(2) - q);
            const Real inner = w_coefficient * (Real(1) - Real(1.5) * q * q + Real(0.75) * q * q * q);
            return q < Real(1) ? inner : w_coefficient * Real(0.25) * b * b * b;
        }
        [[nodiscard]] constexpr Real F(Real r) const {
            const Real q = r * inv_h;
            const Real b = std::max(Real(0), Real(2) - q);
            const Real inner = f_coefficient * (Real(-3) + Real(2.25) * q);
            const Real outer = f_coefficient * Real(-0.75) * b * b / std::max(q, Real(1));
            return q < Real(1) ? inner : outer;
        }
    };
    [[nodiscard]] constexpr Evaluator evaluator() const { return {Real(1) / h, sigma(), sigma() / (h * h)}; }
};

} // namespace granval::sph
