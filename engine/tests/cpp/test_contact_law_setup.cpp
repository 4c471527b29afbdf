// Setup of the laws: model registry, material validation messages, time-step limits on known values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "vtap/contact_laws/contact_model.hpp"
#include "vtap/contact_laws/stable_time_step.hpp"
#include "vtap/material.hpp"

namespace vtap {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(ContactModelRegistry, NamesRoundTripAndUnknownNamesAreListed) {
    EXPECT_EQ(parse_contact_model("linear"), ContactModel::linear_spring_dashpot);
    EXPECT_EQ(parse_contact_model("hertz_mindlin"), ContactModel::hertz_mindlin);
    for (const auto& name : contact_model_names()) EXPECT_EQ(contact_model_name(parse_contact_model(name)), name);
    try {
        parse_contact_model("hertz");
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("'hertz'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("'linear'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("'hertz_mindlin'"), std::string::npos) << msg;
    }
}

Material valid() { return Material{2500.0, 5e7, 0.25, 0.5, 0.4, 0.1}; }

// The message names the material, the field, the bad value and the allowed range.
void expect_rejected(const Material& m, const std::string& field, const std::string& value, const std::string& range) {
    try {
        m.validate("glass");
        FAIL() << field << ": no exception";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("'glass'"), std::string::npos) << msg;
        EXPECT_NE(msg.find(field + " = " + value), std::string::npos) << msg;
        EXPECT_NE(msg.find(range), std::string::npos) << msg;
    }
}

TEST(MaterialValidation, EachFieldIsCheckedWithAClearMessage) {
    EXPECT_NO_THROW(valid().validate());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    Material m = valid();
    m.density_kgpm3 = 0.0;
    expect_rejected(m, "density_kgpm3", "0", "0 < density_kgpm3 < inf");
    m = valid();
    m.density_kgpm3 = inf;
    expect_rejected(m, "density_kgpm3", "inf", "0 < density_kgpm3 < inf");
    m = valid();
    m.youngs_modulus_pa = -1e7;
    expect_rejected(m, "youngs_modulus_pa", "-10000000", "0 < youngs_modulus_pa < inf");
    m = valid();
    m.poisson_ratio = 0.5;
    expect_rejected(m, "poisson_ratio", "0.5", "-1 < poisson_ratio < 0.5");
    m = valid();
    m.poisson_ratio = -1.0;
    expect_rejected(m, "poisson_ratio", "-1", "-1 < poisson_ratio < 0.5");
    m = valid();
    m.restitution = 0.0;
    expect_rejected(m, "restitution", "0", "0 < restitution <= 1");
    m = valid();
    m.restitution = 1.01;
    expect_rejected(m, "restitution", "1.01", "0 < restitution <= 1");
    m = valid();
    m.restitution = nan;
    expect_rejected(m, "restitution", "nan", "0 < restitution <= 1");
    m = valid();
    m.friction = -0.1;
    expect_rejected(m, "friction", "-0.1", "0 <= friction < inf");
    m = valid();
    m.rolling_friction = nan;
    expect_rejected(m, "rolling_friction", "nan", "0 <= rolling_friction < inf");
    m = valid();
    m.restitution = 1.0;  // boundaries that are allowed
    m.friction = 0.0;
    m.rolling_friction = 0.0;
    EXPECT_NO_THROW(m.validate());
}

// Rayleigh time by hand: G = 5e7 / 2.5 = 2e7 Pa; t_R = pi 1e-3 sqrt(2500 / 2e7) / (0.1631 * 0.25 + 0.8766).
TEST(StableTimeStep, RayleighAndHertzTimesOnKnownValues) {
    const Material m = valid();
    const double t_r = kPi * 1e-3 * std::sqrt(2500.0 / 2e7) / (0.1631 * 0.25 + 0.8766);
    EXPECT_NEAR(rayleigh_time_s(m, 1e-3), t_r, 1e-15 * t_r);
    EXPECT_NEAR(t_r, 3.8288e-5, 1e-9);  // = 3.51240e-5 / 0.917375
    // Hertz contact time, 2.8683 (m*^2 / (R* E*^2 v))^(1/5)
    const double t_c = hertz_contact_time_s(2e7, 5e-4, 5e-6, 1.0);
    EXPECT_NEAR(t_c, 2.8682656992 * std::pow(25e-12 / (5e-4 * 4e14), 0.2), 1e-12);
    EXPECT_EQ(hertz_contact_time_s(2e7, 5e-4, 5e-6, 0.0), std::numeric_limits<double>::infinity());
}

TEST(StableTimeStep, StepsPerContactGrowWithDissipation) {
    EXPECT_DOUBLE_EQ(min_steps_per_contact(ContactModel::hertz_mindlin, 1.0), 20.0);
    EXPECT_DOUBLE_EQ(min_steps_per_contact(ContactModel::hertz_mindlin, 0.5), 50.0);
    EXPECT_DOUBLE_EQ(min_steps_per_contact(ContactModel::hertz_mindlin, 0.2), 200.0);
    EXPECT_DOUBLE_EQ(min_steps_per_contact(ContactModel::linear_spring_dashpot, 0.5), 135.0);
    EXPECT_DOUBLE_EQ(min_steps_per_contact(ContactModel::linear_spring_dashpot, 0.95), 20.0);
}

TEST(StableTimeStep, HertzLimitIsRayleighOrContactTime) {
    const Material m = valid();
    const double r = 1e-3, mass = 2500.0 * 4.0 / 3.0 * kPi * 1e-9;
    const double t_r = rayleigh_time_s(m, r);
    // no impacts: the Rayleigh fraction alone
    EXPECT_NEAR(stable_dt_s(ContactModel::hertz_mindlin, {m}, r, 0.0), 0.2 * t_r, 1e-15 * t_r);
    // fast impacts: the contact time of the smallest pair over N(e = 0.5) = 50 steps
    const double e_star = 5e7 / (2.0 * (1.0 - 0.0625));
    const double t_c = hertz_contact_time_s(e_star, 0.5 * r, 0.5 * mass, 20.0);
    ASSERT_LT(t_c / 50.0, 0.2 * t_r);
    EXPECT_NEAR(stable_dt_s(ContactModel::hertz_mindlin, {m}, r, 20.0), t_c / 50.0, 1e-12 * t_c);
    // a stiff wall shortens the grain-wall contact and so the limit
    const Material steel{7800.0, 2e11, 0.3, 0.5, 0.4, 0.0};
    EXPECT_LT(stable_dt_s(ContactModel::hertz_mindlin, {m}, r, 20.0, {steel}),
              stable_dt_s(ContactModel::hertz_mindlin, {m}, r, 20.0));
    // smaller grains, smaller limit (t_R and t_c both scale with r)
    EXPECT_NEAR(stable_dt_s(ContactModel::hertz_mindlin, {m}, 0.5 * r, 20.0),
                0.5 * stable_dt_s(ContactModel::hertz_mindlin, {m}, r, 20.0), 1e-12);
}

TEST(StableTimeStep, LinearLimitIsContactTimeOverSteps) {
    const Material m = valid();
    const double r = 1e-3, mass = 2500.0 * 4.0 / 3.0 * kPi * 1e-9;
    const MaterialPair p = combine_materials(m, m, ContactModel::linear_spring_dashpot);
    const double k_n = p.linear_stiffness_coefficient * std::pow(0.25 * r * r * 0.5 * mass, 0.2);
    const double expected = kPi * std::sqrt(0.5 * mass / k_n) / 135.0;
    // independent of the impact speed
    EXPECT_NEAR(stable_dt_s(ContactModel::linear_spring_dashpot, {m}, r, 0.0), expected, 1e-12 * expected);
    EXPECT_NEAR(stable_dt_s(ContactModel::linear_spring_dashpot, {m}, r, 30.0), expected, 1e-12 * expected);
}

TEST(StableTimeStep, BadArgumentsAreRejected) {
    const Material m = valid();
    EXPECT_THROW(stable_dt_s(ContactModel::hertz_mindlin, {}, 1e-3, 1.0), std::invalid_argument);
    EXPECT_THROW(stable_dt_s(ContactModel::hertz_mindlin, {m}, 0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(stable_dt_s(ContactModel::hertz_mindlin, {m}, 1e-3, -1.0), std::invalid_argument);
    EXPECT_THROW(stable_dt_s(ContactModel::hertz_mindlin, {m}, 1e-3, std::nan("")), std::invalid_argument);
    Material bad = m;
    bad.poisson_ratio = 0.7;
    EXPECT_THROW(stable_dt_s(ContactModel::hertz_mindlin, {m, bad}, 1e-3, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vtap
