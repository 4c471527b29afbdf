// Test helper (helper C's contact-law tests): a head-on impact integrated exactly as the world integrates it.
#pragma once

#include <algorithm>
#include <cmath>
#include <ostream>

#include "vtap/contact_laws/contact_law.hpp"

namespace vtap {
// Readable parameter names in gtest output ("linear", "hertz_mindlin").
inline void PrintTo(ContactModel model, std::ostream* os) { *os << contact_model_name(model); }
}  // namespace vtap

namespace vtap::test {

struct ImpactResult {
    double restitution;     // rebound / impact speed, taken when the overlap has returned to 0
    double max_overlap_m;
    double max_force_n;
    double contact_time_s;  // sampled: steps with overlap > 0 times dt
};

// Relative coordinate of a head-on impact (reduced mass m_eff, effective radius r_eff) at speed v0, no gravity.
// Velocity Verlet as in the world: v += dt/2 a; x += dt v; F = law(x, v_half); v += dt/2 a, so the damping sees the
// half-step velocity. `phase` in (0, 1] places the first touch inside a step: the gap at the start is phase * v0 dt.
inline ImpactResult simulate_normal_impact(ContactModel model, const MaterialPair& pair, double r_eff_m,
                                           double m_eff_kg, double v0_mps, double dt_s, double phase = 0.5) {
    double gap = phase * v0_mps * dt_s;  // distance - (r_i + r_j); overlap = -gap
    double v = -v0_mps;                  // d(gap)/dt
    double force = 0.0;
    Vec3 history = Vec3::Zero();
    ImpactResult result{0.0, 0.0, 0.0, 0.0};
    bool touched = false;
    for (long step = 0; step < 100000000L; ++step) {
        const double v_half = v + 0.5 * dt_s * force / m_eff_kg;
        gap += dt_s * v_half;
        force = 0.0;
        if (gap < 0.0) {
            touched = true;
            result.contact_time_s += dt_s;
            const ContactKinematics kin{Vec3::UnitZ(), -gap, Vec3(0.0, 0.0, v_half), Vec3::Zero(),
                                        r_eff_m,       m_eff_kg, dt_s};
            force = compute_contact(model, pair, kin, history).normal_force_n;
            result.max_overlap_m = std::max(result.max_overlap_m, -gap);
            result.max_force_n = std::max(result.max_force_n, force);
        } else {
            history.setZero();
        }
        v = v_half + 0.5 * dt_s * force / m_eff_kg;
        if (touched && gap >= 0.0) break;
    }
    result.restitution = v / v0_mps;
    return result;
}

// Worst relative restitution error over `phases` evenly spread first-touch phases.
inline double worst_restitution_error(ContactModel model, const MaterialPair& pair, double r_eff_m, double m_eff_kg,
                                      double v0_mps, double dt_s, int phases) {
    double worst = 0.0;
    for (int k = 0; k < phases; ++k) {
        const double phase = (k + 0.5) / phases;
        const double e = simulate_normal_impact(model, pair, r_eff_m, m_eff_kg, v0_mps, dt_s, phase).restitution;
        worst = std::max(worst, std::abs(e - pair.restitution) / pair.restitution);
    }
    return worst;
}

}  // namespace vtap::test
