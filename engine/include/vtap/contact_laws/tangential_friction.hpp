// Pieces shared by the laws: the tangential spring history and the Coulomb cap, rolling resistance.
#pragma once

#include <cmath>

#include "vtap/contact_laws/contact_kinematics.hpp"

namespace vtap::contact_detail {

// Rotates the stored tangential spring displacement into the current tangent plane (the contact frame turns as the
// grains roll), keeping its length (LIGGGHTS/LAMMPS practice: rotation, not a plain projection that would shrink
// the spring), then adds this step's tangential displacement v_t dt.
inline void update_tangential_history(const Vec3& normal, const Vec3& v_tangential_mps, double dt_s, Vec3& history_m) {
    const double old_length_sq = history_m.squaredNorm();
    if (old_length_sq > 0.0) {
        history_m -= history_m.dot(normal) * normal;
        const double projected_length_sq = history_m.squaredNorm();
        if (projected_length_sq > 0.0) {
            history_m *= std::sqrt(old_length_sq / projected_length_sq);
        }
    }
    history_m += v_tangential_mps * dt_s;
}

// Tangential force from spring (stiffness k_t) and dashpot (c_t), Coulomb-capped at mu F_n.
// Sliding (|k_t xi| > mu F_n): the spring is rescaled so that |k_t xi| = mu F_n and the force is the spring force
// alone (no dashpot while sliding, as in LIGGGHTS); this keeps the history consistent with the force and makes the
// contact stick again as soon as the tangential motion reverses. Sticking: spring + dashpot, the sum capped at
// mu F_n (the spring is left alone in that case).
inline Vec3 capped_tangential_force(double k_t, double c_t, double mu_times_fn, const Vec3& v_tangential_mps,
                                    Vec3& history_m) {
    const double spring_sq = k_t * k_t * history_m.squaredNorm();
    const double cap_sq = mu_times_fn * mu_times_fn;
    if (spring_sq > cap_sq) {
        // spring_sq > cap_sq >= 0, so the history is non-zero here
        history_m *= std::sqrt(cap_sq / spring_sq);
        return -k_t * history_m;
    }
    Vec3 force = -k_t * history_m - c_t * v_tangential_mps;
    const double force_sq = force.squaredNorm();
    if (force_sq > cap_sq) {
        force *= std::sqrt(cap_sq / force_sq);
    }
    return force;
}

// Constant directional torque (Ai, Chen, Rotter & Ooi 2011, model A; "EPSD"-type): |M| = mu_r R* F_n opposing the
// rolling part of omega_i - omega_j (its component in the tangent plane; twisting about the normal is not rolling).
// Zero when mu_r = 0 or there is no relative rolling. Known property of model A: the torque flips sign with the
// relative rotation, so a grain at rest may chatter at the level of mu_r R* F_n dt / I.
inline Vec3 rolling_resistance_torque(double mu_r, double r_eff_m, double normal_force_n, const Vec3& normal,
                                      const Vec3& w_rel_radps) {
    if (mu_r <= 0.0 || normal_force_n <= 0.0) return Vec3::Zero();
    const Vec3 w_rolling = w_rel_radps - w_rel_radps.dot(normal) * normal;
    const double w_norm = w_rolling.norm();
    if (!(w_norm > 0.0)) return Vec3::Zero();
    return (-mu_r * r_eff_m * normal_force_n / w_norm) * w_rolling;
}

}  // namespace vtap::contact_detail
