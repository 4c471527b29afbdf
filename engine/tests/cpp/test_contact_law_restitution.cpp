// Normal impact: effective restitution, Hertz's analytic impact, the damping inversion and the time-step limit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_contact_law_impact.hpp"
#include "vtap/contact_laws/contact_law.hpp"
#include "vtap/contact_laws/restitution_damping.hpp"
#include "vtap/contact_laws/stable_time_step.hpp"
#include "vtap/material_pair.hpp"

namespace vtap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Glass-like grain with a softened modulus, as DEM runs use (values only set the scales; results are dimensionless).
Material glass(double restitution) { return Material{2500.0, 5e7, 0.25, restitution, 0.4, 0.0}; }

struct Grain {
    double radius_m = 1e-3;
    double mass_kg() const { return 2500.0 * 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m; }
};

// Elastic reference time of the pair: Hertz at speed v, or pi sqrt(m*/k_n) for the linear spring.
double elastic_contact_time(ContactModel model, const MaterialPair& pair, double r_eff, double m_eff, double v) {
    if (model == ContactModel::hertz_mindlin)
        return hertz_contact_time_s(pair.effective_youngs_modulus_pa, r_eff, m_eff, v);
    return kPi * std::sqrt(m_eff / LinearSpringDashpot::normal_stiffness_npm(pair, r_eff, m_eff));
}

const std::vector<double> kRestitutions{0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};

class RestitutionPerLaw : public ::testing::TestWithParam<ContactModel> {};

// At a fine step (2000 steps per elastic contact) the integrated impact reproduces the requested e. The remaining
// error is the integrator's (first order in dt, <= 0.2 % here for the worst first-touch phase); 0.5 % is the
// brief's bound and leaves room for it.
TEST_P(RestitutionPerLaw, SmallStepReproducesRequestedRestitution) {
    const ContactModel model = GetParam();
    const Grain g;
    const double r_eff = 0.5 * g.radius_m, m_eff = 0.5 * g.mass_kg(), v0 = 0.7;
    for (double e : kRestitutions) {
        const MaterialPair pair = combine_materials(glass(e), glass(e), model);
        const double dt = elastic_contact_time(model, pair, r_eff, m_eff, v0) / 2000.0;
        const double error = test::worst_restitution_error(model, pair, r_eff, m_eff, v0, dt, 8);
        EXPECT_LT(error, 0.005) << contact_model_name(model) << " e = " << e;
    }
}

// Velocity independence (the property the setup-time damping solve relies on).
TEST_P(RestitutionPerLaw, RestitutionDoesNotDependOnImpactSpeed) {
    const ContactModel model = GetParam();
    const Grain g;
    const MaterialPair pair = combine_materials(glass(0.4), glass(0.4), model);
    for (double v0 : {0.05, 0.5, 5.0}) {
        const double dt = elastic_contact_time(model, pair, g.radius_m, g.mass_kg(), v0) / 2000.0;
        const auto r = test::simulate_normal_impact(model, pair, g.radius_m, g.mass_kg(), v0, dt);
        EXPECT_NEAR(r.restitution, 0.4, 0.4 * 0.005) << "v0 = " << v0;
    }
}

// The limit stable_dt_s returns is what the world accepts, so at that step the world's integrator must still give
// e within 1 % (worst of 32 first-touch phases), for grain-grain and grain-wall impacts at the maximum speed.
TEST_P(RestitutionPerLaw, StableTimeStepKeepsRestitutionWithinOnePercent) {
    const ContactModel model = GetParam();
    const Grain g;
    const double v_max = 2.0;
    for (double e : kRestitutions) {
        const Material m = glass(e);
        const Material wall{7800.0, 2e11, 0.3, e, 0.4, 0.0};
        // grains alone (no wall in the list, so the grain pair sets the limit), then grains on a stiff steel wall
        const double dt_grains = stable_dt_s(model, {m}, g.radius_m, v_max);
        const MaterialPair grains = combine_materials(m, m, model);
        EXPECT_LT(test::worst_restitution_error(model, grains, 0.5 * g.radius_m, 0.5 * g.mass_kg(), v_max, dt_grains,
                                                32),
                  0.01)
            << contact_model_name(model) << " grain-grain e = " << e;
        const double dt_wall = stable_dt_s(model, {m}, g.radius_m, v_max, {wall});
        const MaterialPair on_wall = combine_materials(m, wall, model);
        EXPECT_LT(test::worst_restitution_error(model, on_wall, g.radius_m, g.mass_kg(), v_max, dt_wall, 32), 0.01)
            << contact_model_name(model) << " grain-wall e = " << e;
    }
}

INSTANTIATE_TEST_SUITE_P(Laws, RestitutionPerLaw,
                         ::testing::Values(ContactModel::linear_spring_dashpot, ContactModel::hertz_mindlin),
                         [](const auto& param_info) { return contact_model_name(param_info.param); });

// Hertz with e = 1 against the analytic impact (Johnson 1985, Contact Mechanics, ch. 11):
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) delta_max^(3/2),
//   t_c = 2.9433 delta_max / v.
// 4000 steps per contact: overlap and force are sampled at steps, so their maxima are low by O((dt/t_c)^2)
// (< 1e-5), the contact time is resolved to one step (2.5e-4); 1 % is the brief's bound.
TEST(HertzImpact, ElasticImpactMatchesHertzTheory) {
    const Grain g;
    const MaterialPair pair = combine_materials(glass(1.0), glass(1.0), ContactModel::hertz_mindlin);
    const double r_eff = 0.5 * g.radius_m, m_eff = 0.5 * g.mass_kg(), v0 = 1.3;
    const double e_star = pair.effective_youngs_modulus_pa;
    const double delta_max = std::pow(15.0 * m_eff * v0 * v0 / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
    const double f_max = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(delta_max, 1.5);
    const double t_c = hertz_contact_time_s(e_star, r_eff, m_eff, v0);
    EXPECT_NEAR(t_c, 2.9432751843 * delta_max / v0, 1e-9 * t_c);  // the two forms of the contact time agree

    const auto r = test::simulate_normal_impact(ContactModel::hertz_mindlin, pair, r_eff, m_eff, v0, t_c / 4000.0);
    EXPECT_NEAR(r.max_overlap_m, delta_max, 0.01 * delta_max);
    EXPECT_NEAR(r.max_force_n, f_max, 0.01 * f_max);
    EXPECT_NEAR(r.contact_time_s, t_c, 0.01 * t_c);
    EXPECT_NEAR(r.restitution, 1.0, 1e-4);
    // much tighter than the brief's 1 %, documenting the actual accuracy
    EXPECT_NEAR(r.max_overlap_m, delta_max, 1e-4 * delta_max);
    EXPECT_NEAR(r.max_force_n, f_max, 1e-4 * f_max);
    EXPECT_NEAR(r.contact_time_s, t_c, 1e-3 * t_c);
}

// The linear stiffness is matched to Hertz at the characteristic speed: an elastic linear impact at that speed has
// Hertz's maximum overlap (LIGGGHTS hooke mapping).
TEST(LinearImpact, StiffnessMatchesHertzOverlapAtCharacteristicSpeed) {
    const Grain g;
    const double v_c = 0.8;
    const MaterialPair pair = combine_materials(glass(1.0), glass(1.0), ContactModel::linear_spring_dashpot, v_c);
    const double r_eff = 0.5 * g.radius_m, m_eff = 0.5 * g.mass_kg();
    const double k_n = LinearSpringDashpot::normal_stiffness_npm(pair, r_eff, m_eff);
    const double hertz_delta_max =
        std::pow(15.0 * m_eff * v_c * v_c / (16.0 * pair.effective_youngs_modulus_pa * std::sqrt(r_eff)), 0.4);
    EXPECT_NEAR(v_c * std::sqrt(m_eff / k_n), hertz_delta_max, 1e-12 * hertz_delta_max);
    const auto r = test::simulate_normal_impact(ContactModel::linear_spring_dashpot, pair, r_eff, m_eff, v_c,
                                                kPi * std::sqrt(m_eff / k_n) / 4000.0);
    EXPECT_NEAR(r.max_overlap_m, hertz_delta_max, 1e-4 * hertz_delta_max);
}

// The damping inversion: closed-form linear relation, its inverse, and the Hertz ODE integrated independently.
TEST(RestitutionDamping, InversionIsExactAndHertzMapsOntoLinear) {
    EXPECT_EQ(linear_damping_ratio_for_restitution(1.0), 0.0);
    EXPECT_EQ(hertz_damping_beta_for_restitution(1.0), 0.0);
    EXPECT_NEAR(linear_effective_restitution(0.0), 1.0, 1e-15);
    EXPECT_NEAR(linear_effective_restitution(1.0), std::exp(-2.0), 1e-15);  // critical damping, closed form
    for (double e : {0.01, 0.1, 0.2, 0.5, 0.8, 0.95, 0.999}) {
        const double zeta = linear_damping_ratio_for_restitution(e);
        EXPECT_NEAR(linear_effective_restitution(zeta), e, 1e-9 * e) << "e = " << e;
        const double beta = hertz_damping_beta_for_restitution(e);
        // RK4 integration of x'' = -x^1.5 - sqrt(5) beta x^0.25 x' (about 1e-10 accurate)
        EXPECT_NEAR(hertz_effective_restitution(beta), e, 1e-8) << "e = " << e;
        // clipping matters: the textbook closed form (contact ending at zero overlap) damps too little
        const double l = std::log(e);
        EXPECT_GT(zeta, -l / std::sqrt(l * l + kPi * kPi)) << "e = " << e;
    }
    // continuity across the branches zeta = 1/sqrt(2) and zeta = 1
    for (double z0 : {1.0 / std::sqrt(2.0), 1.0}) {
        EXPECT_NEAR(linear_effective_restitution(z0 - 1e-9), linear_effective_restitution(z0 + 1e-9), 1e-8);
        EXPECT_NEAR(linear_contact_duration_dimensionless(z0 - 1e-9), linear_contact_duration_dimensionless(z0 + 1e-9),
                    1e-7);
    }
    EXPECT_THROW(linear_damping_ratio_for_restitution(0.0), std::invalid_argument);
    EXPECT_THROW(hertz_damping_beta_for_restitution(1.5), std::invalid_argument);
}

}  // namespace
}  // namespace vtap
