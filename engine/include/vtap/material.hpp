// Bulk material of a grain species or of a wall.
//
// Every field is a physical quantity in SI units; the contact laws derive their stiffness and damping from these
// (see material_pair.hpp and CONTACT_LAWS.md). Defaults are deliberately absent: a scenario must state its material.
#pragma once

#include <string>

namespace vtap {

struct Material {
    double density_kgpm3;        // solid (true) density of the grain, kg/m^3; > 0
    double youngs_modulus_pa;    // Young's modulus E, Pa; > 0 (DEM often uses a softened E, e.g. 1e7..1e8 Pa)
    double poisson_ratio;        // Poisson's ratio nu; -1 < nu < 0.5 (0.5 excluded: G and the Rayleigh time need it)
    double restitution;          // normal coefficient of restitution e (rebound / impact speed); 0 < e <= 1
    double friction;             // Coulomb sliding friction coefficient mu; >= 0
    double rolling_friction = 0.0;  // rolling resistance coefficient mu_r (|M| = mu_r R* F_n); >= 0, 0 = off

    // Shear modulus G = E / (2 (1 + nu)).
    double shear_modulus_pa() const { return youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio)); }

    // Throws std::invalid_argument naming the field, its value and the allowed range, e.g.
    // "material 'glass': poisson_ratio = 0.7 is outside the allowed range -1 < poisson_ratio < 0.5".
    // `name` only labels the message (species or wall name).
    void validate(const std::string& name = "") const;
};

}  // namespace vtap
