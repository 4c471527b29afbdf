#include "vtap/material_pair.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "vtap/contact_laws/restitution_damping.hpp"

namespace vtap {

MaterialPair combine_materials(const Material& a, const Material& b, ContactModel model,
                               double characteristic_speed_mps) {
    a.validate("a");
    b.validate("b");
    if (!(std::isfinite(characteristic_speed_mps) && characteristic_speed_mps > 0.0)) {
        std::ostringstream msg;
        msg << "combine_materials: characteristic_speed_mps = " << characteristic_speed_mps
            << " is outside the allowed range 0 < characteristic_speed_mps < inf";
        throw std::invalid_argument(msg.str());
    }
    MaterialPair pair;
    pair.model = model;
    pair.effective_youngs_modulus_pa =
        1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_pa +
               (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_pa);
    pair.effective_shear_modulus_pa =
        1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus_pa() + (2.0 - b.poisson_ratio) / b.shear_modulus_pa());
    pair.restitution = std::sqrt(a.restitution * b.restitution);
    pair.friction = std::sqrt(a.friction * b.friction);
    pair.rolling_friction = std::sqrt(a.rolling_friction * b.rolling_friction);
    pair.tangential_to_normal_stiffness_ratio = 4.0 * pair.effective_shear_modulus_pa / pair.effective_youngs_modulus_pa;
    pair.sqrt_tangential_to_normal_stiffness_ratio = std::sqrt(pair.tangential_to_normal_stiffness_ratio);

    switch (model) {
        case ContactModel::hertz_mindlin:
            pair.hertz_damping_beta = hertz_damping_beta_for_restitution(pair.restitution);
            break;
        case ContactModel::linear_spring_dashpot: {
            const double e_star = pair.effective_youngs_modulus_pa;
            // k_n = 16/15 E*^(4/5) (15 v_c^2 / 16)^(1/5) (R*^2 m*)^(1/5)  (see linear_spring_dashpot.hpp)
            pair.linear_stiffness_coefficient =
                16.0 / 15.0 * std::pow(e_star, 0.8) *
                std::pow(15.0 * characteristic_speed_mps * characteristic_speed_mps / 16.0, 0.2);
            pair.linear_damping_ratio = linear_damping_ratio_for_restitution(pair.restitution);
            pair.characteristic_speed_mps = characteristic_speed_mps;
            break;
        }
        default:
            throw std::invalid_argument("combine_materials: unknown ContactModel value");
    }
    return pair;
}

}  // namespace vtap
