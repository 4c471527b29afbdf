// Linear spring-dashpot contact law (Cundall & Strack 1979) with Coulomb friction.
//
//   normal:      F_n = max(0, k_n delta - c_n v_n),   c_n = 2 zeta sqrt(m* k_n)
//   tangential:  xi rotated into the tangent plane, xi += v_t dt,
//                F_t = -k_t xi - c_t v_t,  k_t = (4 G*/E*) k_n,  c_t = 2 zeta sqrt(m* k_t),  |F_t| <= mu F_n
//   rolling:     |M| = mu_r R* F_n against the relative rolling rotation (off when mu_r = 0)
//
// Stiffness from physical quantities (LIGGGHTS-PUBLIC gran model hooke; Di Renzo & Di Maio 2004, Chem. Eng. Sci.
// 59:525): k_n is chosen so that the linear spring's maximum overlap at the characteristic impact speed v_c equals
// Hertz's, delta_max = (15 m* v_c^2 / (16 E* sqrt(R*)))^(2/5):
//   k_n = 16/15 sqrt(R*) E* (15 m* v_c^2 / (16 sqrt(R*) E*))^(1/5) = C (R*^2 m*)^(1/5),  C = 16/15 E*^(4/5) (15 v_c^2/16)^(1/5)
// The tangential ratio 4 G*/E* is the ratio of Mindlin's to Hertz's incremental stiffness (2(1-nu)/(2-nu) for
// equal materials).
// Damping: zeta is solved at setup so that the effective restitution of the clipped law (the contact ends with the
// rebound speed reached when F_n first returns to 0) equals e exactly (linear_damping_ratio_for_restitution).
#pragma once

#include <cmath>

#include "vtap/contact_laws/contact_kinematics.hpp"
#include "vtap/contact_laws/tangential_friction.hpp"
#include "vtap/material_pair.hpp"

namespace vtap {

struct LinearSpringDashpot {
    static constexpr ContactModel model = ContactModel::linear_spring_dashpot;

    // k_n for a contact with effective radius r_eff_m and effective mass m_eff_kg.
    static double normal_stiffness_npm(const MaterialPair& pair, double r_eff_m, double m_eff_kg) {
        return pair.linear_stiffness_coefficient * std::pow(r_eff_m * r_eff_m * m_eff_kg, 0.2);
    }

    static ContactForce compute(const MaterialPair& pair, const ContactKinematics& kin, Vec3& tangential_history_m) {
        ContactForce out;
        const double k_n = normal_stiffness_npm(pair, kin.r_eff_m, kin.m_eff_kg);
        const double k_t = pair.tangential_to_normal_stiffness_ratio * k_n;
        const double c_n = 2.0 * pair.linear_damping_ratio * std::sqrt(kin.m_eff_kg * k_n);
        const double c_t = pair.sqrt_tangential_to_normal_stiffness_ratio * c_n;  // 2 zeta sqrt(m* k_t)

        const double v_n = kin.v_rel_mps.dot(kin.normal);
        const double f_trial = k_n * kin.overlap_m - c_n * v_n;
        const double f_n = f_trial > 0.0 ? f_trial : 0.0;
        out.normal_force_n = f_n;

        const Vec3 v_t = kin.v_rel_mps - v_n * kin.normal;
        contact_detail::update_tangential_history(kin.normal, v_t, kin.dt_s, tangential_history_m);
        out.tangential_force_n =
            contact_detail::capped_tangential_force(k_t, c_t, pair.friction * f_n, v_t, tangential_history_m);
        out.force_on_i_n = f_n * kin.normal + out.tangential_force_n;
        out.rolling_torque_on_i_nm = contact_detail::rolling_resistance_torque(pair.rolling_friction, kin.r_eff_m, f_n,
                                                                               kin.normal, kin.w_rel_radps);
        return out;
    }
};

}  // namespace vtap
