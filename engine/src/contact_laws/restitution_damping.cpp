// Damping constants from the coefficient of restitution (see restitution_damping.hpp for the definitions).
#include "vtap/contact_laws/restitution_damping.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vtap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance = 1e-12;  // on the restitution, in the root finder

void check_restitution(double restitution, const char* who) {
    if (!(restitution > 0.0 && restitution <= 1.0)) {
        std::ostringstream msg;
        msg.precision(17);
        msg << who << ": restitution = " << restitution << " is outside the allowed range 0 < restitution <= 1";
        throw std::invalid_argument(msg.str());
    }
}

// Solves e(c) = target for c >= 0 where e is continuous and strictly decreasing with e(0) = 1 and e -> 0 as c -> inf.
// Bracket by doubling, then Illinois regula falsi (superlinear, never leaves the bracket).
template <class EffectiveRestitution>
double invert_decreasing(EffectiveRestitution&& e_of, double target, double first_guess) {
    double lo = 0.0, e_lo = 1.0;
    double hi = first_guess > 0.0 ? first_guess : 0.1;
    double e_hi = e_of(hi);
    while (e_hi > target) {
        lo = hi;
        e_lo = e_hi;
        hi *= 2.0;
        e_hi = e_of(hi);
        if (hi > 1e6) throw std::runtime_error("restitution damping: no bracket found");
    }
    // e_lo >= target >= e_hi
    int side = 0;
    for (int iter = 0; iter < 200; ++iter) {
        const double c = (lo * (e_hi - target) - hi * (e_lo - target)) / (e_hi - e_lo);
        const double e_c = e_of(c);
        if (std::abs(e_c - target) < kTolerance || hi - lo < 1e-15 * hi) return c;
        if (e_c > target) {
            lo = c;
            e_lo = e_c;
            if (side == -1) e_hi = target + 0.5 * (e_hi - target);
            side = -1;
        } else {
            hi = c;
            e_hi = e_c;
            if (side == +1) e_lo = target + 0.5 * (e_lo - target);
            side = +1;
        }
    }
    return 0.5 * (lo + hi);
}

// The closed-form mapping of the (unclipped) linear oscillator: a good first guess for both laws.
double closed_form_ratio(double restitution) {
    const double l = std::log(restitution);
    return -l / std::sqrt(l * l + kPi * kPi);
}

// Dimensionless Hertz impact: x'' = -x^(3/2) - gamma x^(1/4) x',  x(0) = 0, x'(0) = 1.
struct HertzState {
    double x, v;
};

inline double hertz_acceleration(double x, double v, double gamma) {
    const double xp = x > 0.0 ? x : 0.0;
    const double q = std::sqrt(std::sqrt(xp));  // x^(1/4)
    return -xp * std::sqrt(xp) - gamma * q * v;
}

inline double hertz_force(const HertzState& s, double gamma) {
    const double xp = s.x > 0.0 ? s.x : 0.0;
    return xp * std::sqrt(xp) + gamma * std::sqrt(std::sqrt(xp)) * s.v;
}

inline HertzState rk4_step(const HertzState& s, double h, double gamma) {
    const double k1x = s.v, k1v = hertz_acceleration(s.x, s.v, gamma);
    const double k2x = s.v + 0.5 * h * k1v, k2v = hertz_acceleration(s.x + 0.5 * h * k1x, s.v + 0.5 * h * k1v, gamma);
    const double k3x = s.v + 0.5 * h * k2v, k3v = hertz_acceleration(s.x + 0.5 * h * k2x, s.v + 0.5 * h * k2v, gamma);
    const double k4x = s.v + h * k3v, k4v = hertz_acceleration(s.x + h * k3x, s.v + h * k3v, gamma);
    return {s.x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x), s.v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)};
}

// Rebound speed when the clipped force first vanishes (or the overlap returns to 0) during rebound.
// The x^(1/4) factor makes the right-hand side non-smooth at x = 0, which cuts RK4 to low order there: the steps
// start 1e-4 times smaller and grow geometrically, so the start costs ~60 extra steps and no accuracy.
double hertz_rebound_speed(double gamma, double base_step) {
    HertzState s{0.0, 1.0};
    double h = base_step * 1e-4;
    for (int i = 0; i < 1000000; ++i) {
        const HertzState next = rk4_step(s, h, gamma);
        const bool rebounding = next.v < 0.0;
        if (rebounding && (hertz_force(next, gamma) <= 0.0 || next.x <= 0.0)) {
            // Locate the event inside [0, h] by bisection on single RK4 sub-steps from s.
            double a = 0.0, b = h;
            for (int k = 0; k < 100 && b - a > 1e-17; ++k) {
                const double m = 0.5 * (a + b);
                const HertzState mid = rk4_step(s, m, gamma);
                if (mid.v < 0.0 && (hertz_force(mid, gamma) <= 0.0 || mid.x <= 0.0)) b = m; else a = m;
            }
            return -rk4_step(s, b, gamma).v;
        }
        s = next;
        h = std::min(base_step, h * 1.2);
    }
    throw std::runtime_error("hertz_rebound_speed: contact did not end");
}

double hertz_base_step(double gamma) {
    // 1e-3 of the dimensionless time unit (the elastic contact lasts 3.218); smaller for strong damping, whose
    // x^(1/4) v term is stiff (rate gamma x^(1/4) <= gamma).
    return std::min(1e-3, 2e-2 / (gamma > 0.0 ? gamma : 1.0));
}

}  // namespace

double linear_contact_duration_dimensionless(double zeta) {
    if (!(zeta >= 0.0) || !std::isfinite(zeta)) throw std::invalid_argument("linear damping ratio must be >= 0");
    // Force x + 2 zeta x' = 0 during rebound; x(0) = 0, x'(0) = 1 (time in 1/omega_0).
    if (zeta < 1.0) {
        const double w = std::sqrt((1.0 - zeta) * (1.0 + zeta));
        const double y = 2.0 * zeta * w;
        const double c = 1.0 - 2.0 * zeta * zeta;
        // omega t = pi - atan(y / c) for c > 0, atan(y / |c|) for c < 0; written without cancellation near zeta -> 1
        const double wt = c > 0.0 ? kPi - std::atan(y / c) : (c < 0.0 ? std::atan(y / -c) : 0.5 * kPi);
        return wt / w;
    }
    if (zeta == 1.0) return 2.0;
    const double s = std::sqrt((zeta - 1.0) * (zeta + 1.0));
    const double d = 2.0 * zeta * zeta - 1.0;
    return std::log1p(4.0 * zeta * s / (d - 2.0 * zeta * s)) / (2.0 * s);
}

double linear_effective_restitution(double zeta) {
    const double t = linear_contact_duration_dimensionless(zeta);
    if (zeta < 1.0) {
        const double w = std::sqrt((1.0 - zeta) * (1.0 + zeta));
        return std::exp(-zeta * t) * std::abs(std::cos(w * t) - zeta * std::sin(w * t) / w);
    }
    if (zeta == 1.0) return std::exp(-2.0);  // x' = (1 - t) e^-t at t = 2
    const double s = std::sqrt((zeta - 1.0) * (zeta + 1.0));
    return std::exp(-zeta * t) * std::abs(std::cosh(s * t) - zeta * std::sinh(s * t) / s);
}

double linear_damping_ratio_for_restitution(double restitution) {
    check_restitution(restitution, "linear_damping_ratio_for_restitution");
    if (restitution == 1.0) return 0.0;
    return invert_decreasing(linear_effective_restitution, restitution, closed_form_ratio(restitution));
}

double hertz_effective_restitution(double beta) {
    if (!(beta >= 0.0) || !std::isfinite(beta)) throw std::invalid_argument("hertz damping beta must be >= 0");
    const double gamma = std::sqrt(5.0) * beta;  // 2 sqrt(5/6) sqrt(3/2) beta, see hertz_mindlin.hpp
    const double h = hertz_base_step(gamma);
    return hertz_rebound_speed(gamma, h);
}

double hertz_damping_beta_for_restitution(double restitution) {
    check_restitution(restitution, "hertz_damping_beta_for_restitution");
    // Exact: the Tsuji-damped Hertz impact with prefactor 2 sqrt(5/6) maps onto the linear one with zeta = beta
    // (restitution_damping.hpp), including the force-zero end condition. hertz_effective_restitution() integrates
    // the Hertz ODE independently; the tests check that both agree.
    return linear_damping_ratio_for_restitution(restitution);
}

}  // namespace vtap
