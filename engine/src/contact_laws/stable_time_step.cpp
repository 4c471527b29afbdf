#include "vtap/contact_laws/stable_time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "vtap/contact_laws/linear_spring_dashpot.hpp"

namespace vtap {
namespace {

constexpr double kPi = 3.14159265358979323846;
// 2 (2/5) B(2/5, 1/2) (15/16)^(2/5): Hertz contact time factor (see stable_time_step.hpp)
constexpr double kHertzContactTimeFactor = 2.8682656991953;

[[noreturn]] void fail(const char* field, double value, const char* range) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "stable_dt_s: " << field << " = " << value << " is outside the allowed range " << range;
    throw std::invalid_argument(msg.str());
}

double sphere_mass_kg(const Material& m, double radius_m) {
    return m.density_kgpm3 * 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
}

}  // namespace

double min_steps_per_contact(ContactModel model, double restitution) {
    if (!(restitution > 0.0 && restitution <= 1.0)) fail("restitution", restitution, "0 < restitution <= 1");
    const double c = model == ContactModel::hertz_mindlin ? 50.0 : 135.0;
    return std::max(20.0, c * (1.0 - restitution) / restitution);
}

double hertz_contact_time_s(double effective_youngs_modulus_pa, double r_eff_m, double m_eff_kg, double speed_mps) {
    if (!(speed_mps > 0.0)) return std::numeric_limits<double>::infinity();
    return kHertzContactTimeFactor *
           std::pow(m_eff_kg * m_eff_kg / (r_eff_m * effective_youngs_modulus_pa * effective_youngs_modulus_pa *
                                           speed_mps),
                    0.2);
}

double rayleigh_time_s(const Material& material, double radius_m) {
    return kPi * radius_m * std::sqrt(material.density_kgpm3 / material.shear_modulus_pa()) /
           (0.1631 * material.poisson_ratio + 0.8766);
}

double stable_dt_s(ContactModel model, const std::vector<Material>& grain_materials, double min_radius_m,
                   double max_impact_speed_mps, const std::vector<Material>& wall_materials,
                   double characteristic_speed_mps) {
    if (grain_materials.empty()) throw std::invalid_argument("stable_dt_s: grain_materials is empty (need >= 1)");
    if (!(std::isfinite(min_radius_m) && min_radius_m > 0.0))
        fail("min_radius_m", min_radius_m, "0 < min_radius_m < inf");
    if (!(std::isfinite(max_impact_speed_mps) && max_impact_speed_mps >= 0.0))
        fail("max_impact_speed_mps", max_impact_speed_mps, "0 <= max_impact_speed_mps < inf");
    for (std::size_t i = 0; i < grain_materials.size(); ++i) grain_materials[i].validate("grain " + std::to_string(i));
    for (std::size_t i = 0; i < wall_materials.size(); ++i) wall_materials[i].validate("wall " + std::to_string(i));

    // Every contact the materials allow: (R*, m*) of two grains of min radius, and of a min-radius grain on a wall.
    double dt = std::numeric_limits<double>::infinity();
    auto consider = [&](const Material& a, const Material& b, double r_eff_m, double m_eff_kg) {
        const MaterialPair pair = combine_materials(a, b, model, characteristic_speed_mps);
        double t_c = std::numeric_limits<double>::infinity();
        if (model == ContactModel::hertz_mindlin) {
            t_c = hertz_contact_time_s(pair.effective_youngs_modulus_pa, r_eff_m, m_eff_kg, max_impact_speed_mps);
        } else {
            const double k_n = LinearSpringDashpot::normal_stiffness_npm(pair, r_eff_m, m_eff_kg);
            t_c = kPi * std::sqrt(m_eff_kg / k_n);  // elastic duration: the reference of min_steps_per_contact
        }
        dt = std::min(dt, t_c / min_steps_per_contact(model, pair.restitution));
    };
    for (std::size_t i = 0; i < grain_materials.size(); ++i) {
        const Material& a = grain_materials[i];
        const double m_a = sphere_mass_kg(a, min_radius_m);
        if (model == ContactModel::hertz_mindlin) dt = std::min(dt, kRayleighFraction * rayleigh_time_s(a, min_radius_m));
        for (std::size_t j = i; j < grain_materials.size(); ++j) {
            const double m_b = sphere_mass_kg(grain_materials[j], min_radius_m);
            consider(a, grain_materials[j], 0.5 * min_radius_m, m_a * m_b / (m_a + m_b));
        }
        for (const Material& w : wall_materials) consider(a, w, min_radius_m, m_a);
    }
    return dt;
}

}  // namespace vtap
