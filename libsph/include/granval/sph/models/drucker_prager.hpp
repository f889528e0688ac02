#pragma once
// Elastic-perfectly plastic Drucker-Prager soil with non-associated flow, plane strain, as used by
// Wang, Wang, Peng & Meng 2017, Phys. Fluids 29, 103307 (doi:10.1063/1.4986502), Eqs. (1)-(7), with the
// stress regularisation of Bui, Fukagawa, Sako & Ohno 2008, Int. J. Numer. Anal. Meth. Geomech. 32, 1537
// (doi:10.1002/nag.688).
//
// Stress is TENSION POSITIVE (stress.hpp). The yield function is
//     f = sqrt(J2) + alpha I1 - k_c,
// i.e. sqrt(J2) <= k_c - alpha I1 = k_c + 3 alpha p. The paper prints Eq. (1) as -sqrt(J2) = 3 alpha I1 -
// k_c; its own plastic multiplier, Eq. (6) (numerator 3 alpha K e_kk, denominator 27 alpha K sin(psi) + G),
// is the consistency condition of f above (alpha I1, not 3 alpha I1), as in Bui et al. 2008; so is used here.
//
// update() integrates one step: the Jaumann terms of Eq. (4) exactly (a rotation, stress.hpp), then the
// elastic predictor of Eq. (4), then the plastic corrector of Eq. (4) with the multiplier of Eq. (6) taken
// implicitly (Delta lambda = f_trial / (27 alpha K sin psi + G), which is Eq. (6) times dt for a state on the
// cone, and exact for this linear cone), then Bui et al. 2008's tension cracking and radial scaling. For
// integrators that want a rate, stress_rate() is Eq. (4) with Eq. (6) literally.
//
// The plastic potential is H = sqrt(J2) + beta I1 with one of two slopes beta (PlasticPotential):
//   eq3: beta = 3 sin(psi), Eq. (3) as printed. Its plastic volume rate is 9 sin(psi) lambda_dot while the
//        shear rate of Eq. (8), sqrt(J2) of the plastic strain rate, is lambda_dot / 2: the skeleton dilates
//        18 sin(psi) times its shear rate, 18 times what Eq. (8) gives the packing for the same psi.
//   eq8: beta = tan(psi) / 6, so that the plastic volume rate is tan(psi) times that shear rate: the skeleton
//        dilates (psi > 0) or compacts (psi < 0) at exactly the rate of Eq. (8), and the packing the pore
//        water sees (the soil particles' density) follows the same law as the state phi_s of Eqs. (8)-(10).
// The consistency condition of f with H gives Eq. (6) with denominator 9 alpha K beta + G (= 27 alpha K sin
// psi
// + G for eq3) and the corrector -lambda (3 K beta 1 + G s / sqrt(J2)).
#include "granval/sph/models/flow_angles.hpp"
#include "granval/sph/models/stress.hpp"
#include "granval/sph/models/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace granval::sph {

/// Buoyant unit weight (N/m^3) of a packing of solid fraction phi_s: (rho~_s - rho~_l) phi_s g. Dry: rho~_l =
/// 0.
template <class Real>
[[nodiscard]] constexpr Real buoyant_unit_weight(Real grain_density, Real fluid_density, Real solid_fraction,
                                                 Real gravity) {
    return (grain_density - fluid_density) * solid_fraction * gravity;
}

/// One step of the soil stress update.
template <class Real>
struct StressUpdate {
    SymTensor<2, Real> stress;        ///< Pa, tension positive, in the fixed axes at the end of the step
    Real plastic_multiplier{};        ///< Delta lambda of the flow-rule corrector (Eq. 6 times dt), >= 0
    Real plastic_shear_strain{};      ///< sqrt(J2) of the plastic strain increment's deviator (-)
    Real plastic_volumetric_strain{}; ///< trace of the plastic strain increment, > 0 dilation (-)
    bool yielded = false;             ///< any plastic correction: flow rule, apex, or radial scaling
    bool at_apex = false;             ///< Bui 2008 tension cracking: mapped to the apex of the cone
};

/// Result of Bui et al. 2008's regularisation alone.
template <class Real>
struct Regularised {
    SymTensor<2, Real> stress;
    bool at_apex = false; ///< tension cracking applied (the state was beyond the apex)
    bool scaled = false;  ///< the deviator was scaled radially back onto the cone
};

/// Slope of the plastic potential H = sqrt(J2) + beta I1 (see the file comment).
enum class PlasticPotential {
    eq3, ///< beta = 3 sin(psi), Eq. (3) as printed
    eq8, ///< beta = tan(psi) / 6: plastic dilation at the rate of Eq. (8)
};

template <class Real>
struct DruckerPrager {
    using Tensor = SymTensor<2, Real>;

    Real youngs_modulus;  ///< E, Pa
    Real poisson_ratio;   ///< nu, -
    Real friction_angle;  ///< theta, rad (Table I: 25 deg)
    Real dilatancy_angle; ///< psi, rad, used when no dilatancy model supplies one per particle
    Real cohesion;        ///< c, Pa (Table I: 0)
    PlasticPotential potential = PlasticPotential::eq8;

    /// The law's parameters, angles in radians (solvers/parameters.hpp converts the case file's degrees).
    struct Input {
        Real youngs_modulus;
        Real poisson_ratio;
        Real friction_angle;
        Real dilatancy_angle{};
        Real cohesion{};
        PlasticPotential potential = PlasticPotential::eq8;
    };

    /// Validates (granval::Error naming the case-file key, angles in degrees).
    [[nodiscard]] static DruckerPrager from(const Input& in) {
        const DruckerPrager m{in.youngs_modulus,  in.poisson_ratio, in.friction_angle,
                              in.dilatancy_angle, in.cohesion,      in.potential};
        m.validate();
        return m;
    }

    /// Accepted ranges: E > 0, 0 < nu < 0.5, 0 < theta < 90 deg, 0 <= psi <= theta (a fixed psi above theta
    /// dilates more than associated flow; a fixed negative psi compacts without end), c >= 0.
    void validate() const {
        detail::require_positive("soil.youngs_modulus", double(youngs_modulus), "Pa");
        detail::require_between("soil.poisson_ratio", double(poisson_ratio), 0.0, 0.5, "");
        detail::require_between("soil.friction_angle", double(degrees(friction_angle)), 0.0, 90.0, "deg");
        const double theta = double(degrees(friction_angle)), psi = double(degrees(dilatancy_angle));
        detail::require(psi >= 0 && psi <= theta, "soil.dilatancy_angle", psi, "deg",
                        "[0, soil.friction_angle] = [0, " + detail::format_number(theta) + "] deg");
        detail::require_non_negative("soil.cohesion", double(cohesion), "Pa");
    }

    /// Eq. (5): K = E / (3 (1 - 2 nu)).
    [[nodiscard]] constexpr Real bulk_modulus() const {
        return youngs_modulus / (Real(3) * (Real(1) - Real(2) * poisson_ratio));
    }
    /// Eq. (5): G = E / (2 (1 + nu)).
    [[nodiscard]] constexpr Real shear_modulus() const {
        return youngs_modulus / (Real(2) * (Real(1) + poisson_ratio));
    }
    /// P-wave speed sqrt((K + 4G/3) / rho) (m/s), for the time-step bound; rho the density the soil momentum
    /// equation divides by.
    [[nodiscard]] Real elastic_wave_speed(Real density) const {
        return std::sqrt((bulk_modulus() + Real(4) / Real(3) * shear_modulus()) / density);
    }

    [[nodiscard]] constexpr FlowAngles<Real> angles() const { return {friction_angle, dilatancy_angle}; }

    /// beta of H = sqrt(J2) + beta I1 for dilatancy angle psi (rad): 3 sin psi (eq3) or tan psi / 6 (eq8).
    [[nodiscard]] Real potential_slope(Real psi) const {
        return potential == PlasticPotential::eq3 ? Real(3) * std::sin(psi) : std::tan(psi) / Real(6);
    }
    /// Eq. (6)'s denominator: the fall of f per unit plastic multiplier, 9 alpha K beta + G.
    [[nodiscard]] Real plastic_modulus(FlowAngles<Real> a) const {
        return Real(9) * yield_slope(a.friction) * bulk_modulus() * potential_slope(a.dilatancy) +
               shear_modulus();
    }

    /// Eq. (2) / Eq. (11): alpha = tan(theta) / sqrt(9 + 12 tan^2 theta), written as
    /// sin(theta) / sqrt(9 + 3 sin^2 theta) (same value, finite at 90 deg). The angle is clamped to
    /// [0, 90] deg: theta + psi from the dilatancy model can leave that range for extreme packings, and a
    /// negative slope would turn the cone inside out.
    [[nodiscard]] static Real yield_slope(Real friction) {
        const Real t = std::clamp(friction, Real(0), std::numbers::pi_v<Real> / Real(2));
        const Real s = std::sin(t);
        return s / std::sqrt(Real(9) + Real(3) * s * s);
    }
    /// Plane-strain match to Mohr-Coulomb (Bui et al. 2008): k_c = 3 c / sqrt(9 + 12 tan^2 theta)
    /// = 3 c cos(theta) / sqrt(9 + 3 sin^2 theta); the same (effective) angle as alpha.
    [[nodiscard]] Real cohesion_intercept(Real friction) const {
        const Real t = std::clamp(friction, Real(0), std::numbers::pi_v<Real> / Real(2));
        const Real s = std::sin(t);
        return Real(3) * cohesion * std::cos(t) / std::sqrt(Real(9) + Real(3) * s * s);
    }
    /// The largest sqrt(J2) the state's I1 allows: k_c - alpha I1 (negative beyond the apex).
    [[nodiscard]] Real yield_strength(const Tensor& sigma, Real friction) const {
        return cohesion_intercept(friction) - yield_slope(friction) * first_invariant(sigma);
    }
    /// Eq. (1): f = sqrt(J2) + alpha I1 - k_c; f > 0 outside the cone.
    [[nodiscard]] Real yield_function(const Tensor& sigma, Real friction) const {
        return std::sqrt(second_deviatoric_invariant(sigma)) - yield_strength(sigma, friction);
    }

    /// Elastic stress increment of Eq. (4): 2G de + K d(eps_kk) 1, for a strain (rate or increment) eps.
    [[nodiscard]] Tensor elastic_increment(const Tensor& eps) const {
        return Real(2) * shear_modulus() * deviator(eps) +
               Tensor::isotropic(bulk_modulus() * first_invariant(eps));
    }

    /// Eq. (6): lambda_dot = (3 alpha K e_kk + (G / sqrt(J2)) s:e) / (9 alpha K beta + G), for a state on
    /// (or outside) the cone and loading; 0 inside, unloading, at or beyond the apex (regularise() handles
    /// those), or where the denominator is not
    /// positive (strong compaction, psi << 0: the flow-rule corrector is undefined; radial scaling remains).
    [[nodiscard]] Real plastic_multiplier_rate(const Tensor& sigma, const Tensor& eps_dot,
                                               FlowAngles<Real> a) const {
        const Real J2 = second_deviatoric_invariant(sigma);
        const Real sqrt_J2 = std::sqrt(J2);
        const Real strength = yield_strength(sigma, a.friction);
        const Real tol = Real(64) * std::numeric_limits<Real>::epsilon() * (std::abs(strength) + sqrt_J2);
        if (!(J2 > 0) || strength < 0 || sqrt_J2 - strength < -tol) return Real(0);
        const Real alpha = yield_slope(a.friction), K = bulk_modulus(), G = shear_modulus();
        const Real denominator = plastic_modulus(a);
        if (!(denominator > 0)) return Real(0);
        const Real numerator = Real(3) * alpha * K * first_invariant(eps_dot) +
                               G / sqrt_J2 * double_contraction(deviator(sigma), eps_dot);
        return std::max(numerator / denominator, Real(0));
    }

    /// Eq. (4) with Eqs. (6) and (7): the stress rate in fixed axes (Pa/s), for rate-based integrators.
    /// Apply regularise() after each step taken with it.
    [[nodiscard]] Tensor stress_rate(const Tensor& sigma, const VelocityGradient<2, Real>& L,
                                     FlowAngles<Real> a) const {
        const Tensor eps_dot = strain_rate(L);
        Tensor rate = jaumann_rotation_rate(sigma, spin(L)) + elastic_increment(eps_dot);
        const Real lambda_dot = plastic_multiplier_rate(sigma, eps_dot, a);
        if (lambda_dot > 0) {
            const Real sqrt_J2 = std::sqrt(second_deviatoric_invariant(sigma));
            rate -= lambda_dot * (Tensor::isotropic(Real(3) * bulk_modulus() * potential_slope(a.dilatancy)) +
                                  shear_modulus() / sqrt_J2 * deviator(sigma));
        }
        return rate;
    }
    [[nodiscard]] Tensor stress_rate(const Tensor& sigma, const VelocityGradient<2, Real>& L) const {
        return stress_rate(sigma, L, angles());
    }

    /// Bui et al. 2008: tension cracking (a state beyond the apex, k_c - alpha I1 < 0, has its normal
    /// stresses shifted so I1 = k_c / alpha; its deviator then scales to zero, so it lands on the apex: zero
    /// stress for c = 0) and radial scaling of the deviator by r = (k_c - alpha I1) / sqrt(J2) where sqrt(J2)
    /// exceeds the yield strength.
    [[nodiscard]] Regularised<Real> regularise(const Tensor& sigma, Real friction) const {
        const Real alpha = yield_slope(friction), k_c = cohesion_intercept(friction);
        const Real strength = k_c - alpha * first_invariant(sigma);
        if (strength < 0) return {Tensor::isotropic(k_c / (Real(3) * alpha)), true, true};
        const Real sqrt_J2 = std::sqrt(second_deviatoric_invariant(sigma));
        if (!(sqrt_J2 > strength)) return {sigma, false, false};
        const Tensor hydrostatic = sigma - deviator(sigma);
        return {hydrostatic + (strength / sqrt_J2) * deviator(sigma), false, true};
    }

    /// One step dt (s) for a particle with stress sigma (Pa) and velocity gradient L (1/s); the angles are
    /// this particle's for this step (dilatancy.hpp), or angles() for fixed material angles.
    [[nodiscard]] StressUpdate<Real> update(const Tensor& sigma, const VelocityGradient<2, Real>& L, Real dt,
                                            FlowAngles<Real> a) const {
        const Real K = bulk_modulus(), G = shear_modulus();
        const Tensor strain = strain_rate(L) * dt;
        const Tensor rotated = rotate(sigma, spin(L), dt);        // Jaumann terms, Eqs. (4), (7)
        const Tensor trial = rotated + elastic_increment(strain); // elastic part of Eq. (4)

        StressUpdate<Real> out{trial};
        const Real sqrt_J2 = std::sqrt(second_deviatoric_invariant(trial));
        const Real strength = yield_strength(trial, a.friction);
        const Real beta = potential_slope(a.dilatancy);
        const Real denominator = plastic_modulus(a); // Eq. (6)
        if (strength >= 0 && sqrt_J2 > strength && denominator > 0) {
            // Plastic corrector of Eq. (4): -Delta lambda [3 K beta 1 + G / sqrt(J2) s]; along it f falls
            // by (9 alpha K beta + G) per unit Delta lambda, so this Delta lambda lands on the cone.
            const Real dlambda = (sqrt_J2 - strength) / denominator;
            const Real keep = std::max(Real(1) - G * dlambda / sqrt_J2, Real(0));
            out.stress = (trial - deviator(trial)) + keep * deviator(trial) -
                         Tensor::isotropic(Real(3) * K * beta * dlambda);
            out.plastic_multiplier = dlambda;
        }
        const Regularised<Real> reg = regularise(out.stress, a.friction); // Bui et al. 2008
        out.stress = reg.stress;
        out.at_apex = reg.at_apex;
        out.yielded = out.plastic_multiplier > 0 || reg.scaled;
        // Plastic strain = total strain - elastic strain of the stress change (covers every correction).
        const Tensor plastic =
            strain - (Real(1) / (Real(2) * G) * deviator(out.stress - rotated) +
                      Tensor::isotropic(first_invariant(out.stress - rotated) / (Real(9) * K)));
        if (out.yielded) {
            out.plastic_shear_strain = std::sqrt(second_deviatoric_invariant(plastic));
            out.plastic_volumetric_strain = first_invariant(plastic);
        }
        return out;
    }
    [[nodiscard]] StressUpdate<Real> update(const Tensor& sigma, const VelocityGradient<2, Real>& L,
                                            Real dt) const {
        return update(sigma, L, dt, angles());
    }

    /// Geostatic effective stress at `depth` = H - y (m) below the top of a packing of buoyant unit weight
    /// gamma' (buoyant_unit_weight()): sigma_yy = -gamma' depth, sigma_xx = K0 sigma_yy with
    /// K0 = nu / (1 - nu), and plane strain sigma_zz = nu (sigma_xx + sigma_yy) (which equals sigma_xx).
    /// Note: for nu = 0.3 this state has sqrt(J2) / (-alpha I1) = 1.298 at theta = 25 deg, outside the cone;
    /// pass it through regularise() if the first step must not yield everywhere.
    [[nodiscard]] constexpr Tensor geostatic_stress(Real depth, Real unit_weight) const {
        const Real vertical = -unit_weight * depth;
        const Real horizontal = poisson_ratio / (Real(1) - poisson_ratio) * vertical;
        return {horizontal, vertical, poisson_ratio * (horizontal + vertical), Real(0)};
    }
};

} // namespace granval::sph
