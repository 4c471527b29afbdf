// Everything a contact law needs about a pair of materials, derived once at setup from two Materials.
//
// Per-contact quantities (effective radius R*, effective mass m*, overlap) come in ContactKinematics; what is stored
// here depends only on the two materials, so the step loop does no setup work. For a sphere-wall contact use the
// grain's and the wall's Material (R* = r, m* = m are supplied by the caller).
//
// Mixing rules (LAMMPS pair granular, init_one(): effective moduli from both materials, every other coefficient
// the geometric mean when the two differ):
//   1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b
//   1/G* = (2 - nu_a)/G_a + (2 - nu_b)/G_b          (Mindlin 1949; G = E / (2 (1 + nu)))
//   e = sqrt(e_a e_b),  mu = sqrt(mu_a mu_b),  mu_r = sqrt(mu_r_a mu_r_b)
#pragma once

#include "vtap/contact_laws/contact_model.hpp"
#include "vtap/material.hpp"

namespace vtap {

// Characteristic impact speed that fixes the linear law's normal stiffness (see linear_spring_dashpot.hpp).
// 1 m/s: a grain dropped from about 5 cm, above the speeds reached in tapping (a 3 mm tap lifts and drops the bed at
// about 0.25 m/s) and typical of pouring, so overlaps in tapping stay below the Hertz overlap at 1 m/s.
inline constexpr double kDefaultCharacteristicSpeedMps = 1.0;

struct MaterialPair {
    ContactModel model = ContactModel::hertz_mindlin;  // the law the damping constants below were derived for

    double effective_youngs_modulus_pa = 0.0;  // E*
    double effective_shear_modulus_pa = 0.0;   // G*
    double restitution = 1.0;                  // e requested for this pair (the law reproduces it, see below)
    double friction = 0.0;                     // mu  (Coulomb cap |F_t| <= mu F_n)
    double rolling_friction = 0.0;             // mu_r (|M_roll| = mu_r R* F_n), 0 = off

    // k_t / k_n = 4 G*/E* for both laws (Mindlin's S_t over Hertz's S_n; = 2(1-nu)/(2-nu) for equal materials) and its
    // square root (the tangential dashpot is the normal one times it, saving a square root per contact).
    double tangential_to_normal_stiffness_ratio = 0.0;
    double sqrt_tangential_to_normal_stiffness_ratio = 0.0;

    // --- Hertz-Mindlin (model == hertz_mindlin) ---
    // Viscous damping in the Tsuji / LIGGGHTS form: F_damp = -2 sqrt(5/6) beta sqrt(S m*) v, with
    // S_n = 2 E* sqrt(R* delta) (normal) and S_t = 8 G* sqrt(R* delta) (tangential). beta is NOT the closed-form
    // -ln e / sqrt(ln^2 e + pi^2) (that is exact only for a linear spring); it is solved at setup so that the
    // effective restitution of the clipped Hertz impact equals `restitution` (hertz_damping_beta_for_restitution;
    // the clipped Hertz rebound maps exactly onto the clipped linear one with zeta = beta, restitution_damping.hpp).
    double hertz_damping_beta = 0.0;

    // --- Linear spring-dashpot (model == linear_spring_dashpot) ---
    // k_n = linear_stiffness_coefficient * (R*^2 m*)^(1/5): the Hertz overlap at characteristic_speed_mps is matched
    // (LIGGGHTS gran model hooke). k_t = tangential_to_normal_stiffness_ratio * k_n. Damping c = 2 zeta sqrt(m* k), zeta = linear_damping_ratio solved so
    // that the effective restitution of the clipped linear impact equals `restitution`.
    double linear_stiffness_coefficient = 0.0;   // k_n / (R*^2 m*)^(1/5), in N m^-1 / (m^2 kg)^(1/5)
    double linear_damping_ratio = 0.0;           // zeta
    double characteristic_speed_mps = 0.0;       // the speed the linear stiffness was matched at
};

// Validates both materials (std::invalid_argument) and derives the pair for `model`. The damping constants come from
// a closed-form relation inverted by a few root-finder iterations (microseconds). characteristic_speed_mps (> 0,
// finite) only matters for the linear law.
MaterialPair combine_materials(const Material& a, const Material& b, ContactModel model,
                               double characteristic_speed_mps = kDefaultCharacteristicSpeedMps);

}  // namespace vtap
