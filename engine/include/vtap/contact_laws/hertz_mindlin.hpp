// Hertz-Mindlin contact law with restitution-based (Tsuji-type) viscous damping.
//
//   normal:      F_n = max(0, 4/3 E* sqrt(R*) delta^(3/2) - 2 sqrt(5/6) beta sqrt(S_n m*) v_n),  S_n = 2 E* sqrt(R* delta)
//   tangential:  xi rotated into the tangent plane, xi += v_t dt,
//                F_t = -S_t xi - 2 sqrt(5/6) beta sqrt(S_t m*) v_t,  S_t = 8 G* sqrt(R* delta)  (Mindlin no-slip;
//                computed as (4 G*/E*) S_n)
//                |F_t| <= mu F_n (spring rescaled when sliding, see tangential_friction.hpp)
//   rolling:     |M| = mu_r R* F_n against the relative rolling rotation (off when mu_r = 0)
// with v_n = v_rel . n (> 0 separating) and v_t = v_rel - v_n n.
//
// Sources: Hertz (1882); Mindlin (1949); Tsuji, Tanaka & Ishida (1992) Powder Technol. 71:239 (damping
// proportional to sqrt(m* k) delta^(1/4)); the LIGGGHTS-PUBLIC 3.x "hertz" normal / "history" tangential model for
// the S_n, S_t notation and the 2 sqrt(5/6) beta factor. Unlike LIGGGHTS, beta is solved at setup so that the
// effective restitution of the clipped law equals the requested e exactly (hertz_damping_beta_for_restitution).
//
// Header-only and allocation-free: the world's step loop calls HertzMindlin::compute directly.
#pragma once

#include <cmath>

#include "vtap/contact_laws/contact_kinematics.hpp"
#include "vtap/contact_laws/tangential_friction.hpp"
#include "vtap/material_pair.hpp"

namespace vtap {

struct HertzMindlin {
    static constexpr ContactModel model = ContactModel::hertz_mindlin;

    // 2 sqrt(5/6): the damping prefactor of the Tsuji/LIGGGHTS form.
    static constexpr double kDampingPrefactor = 1.8257418583505538;

    static ContactForce compute(const MaterialPair& pair, const ContactKinematics& kin, Vec3& tangential_history_m) {
        ContactForce out;
        const double delta = kin.overlap_m;
        const double sqrt_r_delta = std::sqrt(kin.r_eff_m * delta);
        const double stiffness_normal = 2.0 * pair.effective_youngs_modulus_pa * sqrt_r_delta;  // S_n = dF_n/d delta
        const double stiffness_tangential = pair.tangential_to_normal_stiffness_ratio * stiffness_normal;  // S_t
        const double damping_scale = kDampingPrefactor * pair.hertz_damping_beta;
        const double c_n = damping_scale * std::sqrt(stiffness_normal * kin.m_eff_kg);
        // sqrt(S_t m*) = sqrt(S_t / S_n) sqrt(S_n m*): one square root fewer per contact
        const double c_t = pair.sqrt_tangential_to_normal_stiffness_ratio * c_n;

        const double v_n = kin.v_rel_mps.dot(kin.normal);
        // 4/3 E* sqrt(R*) delta^(3/2) = (2/3) S_n delta
        const double f_trial = (2.0 / 3.0) * stiffness_normal * delta - c_n * v_n;
        const double f_n = f_trial > 0.0 ? f_trial : 0.0;
        out.normal_force_n = f_n;

        const Vec3 v_t = kin.v_rel_mps - v_n * kin.normal;
        contact_detail::update_tangential_history(kin.normal, v_t, kin.dt_s, tangential_history_m);
        out.tangential_force_n = contact_detail::capped_tangential_force(stiffness_tangential, c_t, pair.friction * f_n,
                                                                         v_t, tangential_history_m);
        out.force_on_i_n = f_n * kin.normal + out.tangential_force_n;
        out.rolling_torque_on_i_nm = contact_detail::rolling_resistance_torque(pair.rolling_friction, kin.r_eff_m, f_n,
                                                                               kin.normal, kin.w_rel_radps);
        return out;
    }
};

}  // namespace vtap
