// Input and output of one contact-law evaluation (grain-grain or grain-wall).
#pragma once

#include "vtap/vec3.hpp"

namespace vtap {

struct ContactKinematics {
    Vec3 normal;         // unit vector from j (or the wall) towards i
    double overlap_m;    // delta = r_i + r_j - distance (> 0 when a law is called)
    Vec3 v_rel_mps;      // velocity of i's surface point minus j's at the contact point, including spin terms
    Vec3 w_rel_radps;    // omega_i - omega_j (rolling resistance only)
    double r_eff_m;      // R* = r_i r_j / (r_i + r_j); sphere-wall: r_i
    double m_eff_kg;     // m* = m_i m_j / (m_i + m_j); sphere-wall: m_i
    double dt_s;         // time step (increment of the tangential spring)
};

struct ContactForce {
    double normal_force_n = 0.0;     // F_n >= 0 (clipped: no tensile force)
    Vec3 force_on_i_n = Vec3::Zero();         // F_n normal + tangential force; j gets the opposite
    Vec3 tangential_force_n = Vec3::Zero();   // tangential part alone, on i; the caller adds the torques
                                              // -a_i n x F_t on i and -a_j n x F_t on j (same sign; a = lever
                                              // arm from the centre to the contact point, e.g. r - delta/2)
    Vec3 rolling_torque_on_i_nm = Vec3::Zero();  // rolling resistance on i; j gets the opposite
};

}  // namespace vtap
