// The largest time step the world accepts for a set of materials.
#pragma once

#include <vector>

#include "vtap/contact_laws/contact_model.hpp"
#include "vtap/material.hpp"
#include "vtap/material_pair.hpp"

namespace vtap {

// Steps per (elastic) contact time the limit guarantees for a pair of restitution e:
//   N(e) = max(20, C (1 - e) / e),  C = 50 (Hertz-Mindlin), 135 (linear)
// Measured with the world's velocity Verlet (the damping sees the half-step velocity) on a head-on impact, worst of
// 64 sub-step phases of the first touch, for every dt from this limit down to a quarter of it: the restitution error
// stays below 0.85 % for 0.1 <= e <= 1 (largest near e = 0.85 for the linear law, 0.74 % for Hertz);
// test_contact_law_restitution.cpp re-checks 1 % at the limit. The error is first order in dt and grows with the
// dissipated fraction (the dashpot force jumps at first touch for the linear law, rises as delta^(1/4) for Hertz),
// hence the (1 - e)/e shape; the floor of 20 steps keeps near-elastic contacts, friction and rolling resolved.
double min_steps_per_contact(ContactModel model, double restitution);
// Fraction of the Rayleigh time (Hertz): 20 % is the fraction commonly recommended in DEM practice; LIGGGHTS'
// fix check/timestep/gran leaves it to the user (its documented example warns above 0.1 of both t_R and the Hertz
// time). It guards against stiff, slow systems; for e < 0.8 at a few m/s the restitution criterion above binds first
// (e.g. e = 0.5, 2 m/s, E = 5e7 Pa: 0.05 t_R).
inline constexpr double kRayleighFraction = 0.2;

// Hertz contact duration (elastic, head-on, until separation) at impact speed v:
//   t_c = 2.9433 delta_max / v = 2.8683 (m*^2 / (R* E*^2 v))^(1/5)   (Johnson 1985, Contact Mechanics, ch. 11;
//   the factors are exact: 2 (2/5) B(2/5, 1/2) and that times (15/16)^(2/5))
double hertz_contact_time_s(double effective_youngs_modulus_pa, double r_eff_m, double m_eff_kg, double speed_mps);

// Rayleigh time of a grain: t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766)  (Li, Xu & Thornton 2005)
double rayleigh_time_s(const Material& material, double radius_m);

// grain_materials: the species; wall_materials: optional, only widen the set of pairs (sphere-wall: R* = r, m* = m).
// Every pair of grain materials is evaluated for two grains of min_radius_m (the smallest, lightest pair).
//  hertz_mindlin: min(kRayleighFraction * t_R(smallest grain), min over pairs t_c(max_impact_speed) / N(e_pair));
//                 max_impact_speed_mps = 0 leaves the Rayleigh limit alone (only for grains known to move slowly).
//  linear:        min over pairs pi sqrt(m*/k_n) / N(e_pair) (velocity independent; k_n from characteristic_speed_mps).
// Throws std::invalid_argument for an empty material list, min_radius_m <= 0, max_impact_speed_mps < 0 or non-finite.
double stable_dt_s(ContactModel model, const std::vector<Material>& grain_materials, double min_radius_m,
                   double max_impact_speed_mps, const std::vector<Material>& wall_materials = {},
                   double characteristic_speed_mps = kDefaultCharacteristicSpeedMps);

}  // namespace vtap
