// Damping constants that make the clipped contact laws reproduce a requested coefficient of restitution exactly.
//
// Effective restitution (the definition used throughout the engine and its tests): a head-on impact at speed v0
// without gravity, normal force clipped at 0 (no tension). Once the force returns to 0 during rebound it stays 0
// (for both laws the elastic part shrinks faster than the damping part), so the grains leave with the speed they have
// at that moment: e = that speed / v0. The overlap reaches 0 a little later, in force-free flight; the contact (and
// its tangential history) ends there.
//
// Both impact ODEs are velocity independent in dimensionless form, so the damping constant depends on e only:
//   linear:  x'' = -x - 2 zeta x'                (time in 1/omega_0, x in v0/omega_0)
//   Hertz:   x'' = -x^(3/2) - gamma x^(1/4) x'    (gamma = sqrt(5) beta for the 2 sqrt(5/6) beta prefactor)
// Linear, clipped: the force x + 2 zeta x' first vanishes at omega t* = pi - atan(2 zeta omega / (1 - 2 zeta^2))
// (omega = sqrt(1 - zeta^2); other branches for zeta >= 1/sqrt 2 and zeta >= 1), and e = |x'(t*)| (Schwager &
// Poeschel 2007, Granular Matter 9:465, for the same criterion). Inverted by Illinois regula falsi to |de| < 1e-12.
// Hertz: substituting x = (5/4)^(2/5) z^(4/5) turns the phase-space equation dv/dx = -x^(3/2)/v - gamma x^(1/4) into
// dv/dz = -z/v - 2 beta and the force x^(1/4) (x^(5/4) + gamma v) into a positive multiple of z + 2 beta v: the Hertz
// rebound is exactly the linear one with zeta = beta (Antypov & Elliott 2011, EPL 94:50004, for the unclipped case;
// the clipped end condition maps too). So beta(e) = zeta(e). The closed form beta = -ln e / sqrt(ln^2 e + pi^2) is
// exact only when tensile forces are allowed (contact ends at zero overlap); clipping makes the rebound faster, e.g.
// it gives e = 0.2 at zeta = 0.7312 instead of 0.4560.
#pragma once

namespace vtap {

// Effective restitution of the clipped linear spring-dashpot for damping ratio zeta >= 0 (closed form).
double linear_effective_restitution(double damping_ratio);
// Inverse of linear_effective_restitution for 0 < e <= 1 (e = 1 -> 0). Throws std::invalid_argument outside.
double linear_damping_ratio_for_restitution(double restitution);
// Duration of the clipped linear impact (until F_n returns to 0) in units of 1/omega_0 = sqrt(m*/k_n).
double linear_contact_duration_dimensionless(double damping_ratio);

// Effective restitution of the clipped Tsuji-damped Hertz impact for beta >= 0, by direct RK4 integration of the
// Hertz ODE with event location (about 1e-10 accurate): an independent check of the mapping above.
double hertz_effective_restitution(double damping_beta);
// beta for 0 < e <= 1 (e = 1 -> 0), equal to linear_damping_ratio_for_restitution(e). Throws outside (0, 1].
double hertz_damping_beta_for_restitution(double restitution);

}  // namespace vtap
