// Tangential spring with history, Coulomb cap, history rotation, rolling resistance, dispatch and clipping.
#include <gtest/gtest.h>

#include <cmath>

#include "test_contact_law_impact.hpp"
#include "vtap/contact_laws/contact_law.hpp"
#include "vtap/material_pair.hpp"

namespace vtap {
namespace {

Material grain_material() { return Material{2500.0, 5e7, 0.25, 0.5, 0.4, 0.1}; }

ContactKinematics kinematics(double overlap, const Vec3& v_rel, const Vec3& w_rel = Vec3::Zero()) {
    return ContactKinematics{Vec3::UnitZ(), overlap, v_rel, w_rel, 5e-4, 5e-6, 1e-6};
}

class TangentialPerLaw : public ::testing::TestWithParam<ContactModel> {
protected:
    MaterialPair pair() const { return combine_materials(grain_material(), grain_material(), GetParam()); }
    // k_t of the law at this contact (Mindlin: 8 G* sqrt(R* delta); linear: (4 G*/E*) k_n)
    double k_t(const MaterialPair& p, const ContactKinematics& kin) const {
        if (GetParam() == ContactModel::hertz_mindlin)
            return 8.0 * p.effective_shear_modulus_pa * std::sqrt(kin.r_eff_m * kin.overlap_m);
        return p.tangential_to_normal_stiffness_ratio *
               LinearSpringDashpot::normal_stiffness_npm(p, kin.r_eff_m, kin.m_eff_kg);
    }
    // tangential dashpot (Hertz: 2 sqrt(5/6) beta sqrt(S_t m*); linear: 2 zeta sqrt(m* k_t))
    double c_t(const MaterialPair& p, const ContactKinematics& kin) const {
        if (GetParam() == ContactModel::hertz_mindlin)
            return 2.0 * std::sqrt(5.0 / 6.0) * p.hertz_damping_beta * std::sqrt(k_t(p, kin) * kin.m_eff_kg);
        return 2.0 * p.linear_damping_ratio * std::sqrt(k_t(p, kin) * kin.m_eff_kg);
    }
};

// Sticking, no tangential motion: the force is the spring force -k_t xi, the history unchanged.
TEST_P(TangentialPerLaw, StickingSpringForceIsStiffnessTimesHistory) {
    const MaterialPair p = pair();
    const auto kin = kinematics(2e-6, Vec3::Zero());
    Vec3 history(3e-8, -1e-8, 0.0);
    const Vec3 before = history;
    const ContactForce f = compute_contact(GetParam(), p, kin, history);
    ASSERT_LT(k_t(p, kin) * before.norm(), p.friction * f.normal_force_n);  // really sticking
    EXPECT_TRUE(history.isApprox(before, 1e-15));
    EXPECT_TRUE(f.tangential_force_n.isApprox(-k_t(p, kin) * before, 1e-12));
    EXPECT_TRUE((f.force_on_i_n - f.normal_force_n * kin.normal).isApprox(f.tangential_force_n, 1e-12));
}

// Slow steady tangential motion: the history accumulates v_t dt each step; force = -k_t xi - c_t v_t (sticking).
TEST_P(TangentialPerLaw, HistoryAccumulatesTangentialDisplacement) {
    const MaterialPair p = pair();
    const Vec3 v_t(1e-4, 2e-4, 0.0);
    const auto kin = kinematics(2e-6, v_t + Vec3(0.0, 0.0, 0.0));
    Vec3 history = Vec3::Zero();
    ContactForce f;
    for (int i = 0; i < 10; ++i) f = compute_contact(GetParam(), p, kin, history);
    EXPECT_TRUE(history.isApprox(10.0 * kin.dt_s * v_t, 1e-12));
    ASSERT_LT(f.tangential_force_n.norm(), p.friction * f.normal_force_n);  // still sticking
    ASSERT_GT(c_t(p, kin), 0.0);
    EXPECT_TRUE(f.tangential_force_n.isApprox(-k_t(p, kin) * history - c_t(p, kin) * v_t, 1e-12));
}

// After sliding, reversing the motion unloads the (rescaled) spring at once: the contact sticks again and the force
// follows -k_t xi - c_t v_t from the Coulomb limit downwards (no dead zone, no jump to the opposite limit).
TEST_P(TangentialPerLaw, ReversalAfterSlidingSticksAgain) {
    const MaterialPair p = pair();
    Vec3 history = Vec3::Zero();
    ContactForce f;
    for (int i = 0; i < 2000; ++i) f = compute_contact(GetParam(), p, kinematics(2e-6, Vec3(0.3, 0.0, 0.0)), history);
    const double cap = p.friction * f.normal_force_n;
    const Vec3 xi_sliding = history;
    const auto back = kinematics(2e-6, Vec3(-1e-4, 0.0, 0.0));
    f = compute_contact(GetParam(), p, back, history);
    EXPECT_TRUE(history.isApprox(xi_sliding + back.dt_s * back.v_rel_mps, 1e-12));
    EXPECT_TRUE(f.tangential_force_n.isApprox(-k_t(p, back) * history - c_t(p, back) * back.v_rel_mps, 1e-12));
    EXPECT_LT(f.tangential_force_n.norm(), cap);
    EXPECT_LT(f.tangential_force_n.x(), 0.0);  // still opposing the earlier sliding direction
}

// Sliding: whatever the tangential speed, |F_t| = mu F_n against the motion, and the spring is rescaled to it.
TEST_P(TangentialPerLaw, SlidingSaturatesAtCoulombLimit) {
    const MaterialPair p = pair();
    const Vec3 v_t(0.3, -0.4, 0.0);
    const auto kin = kinematics(2e-6, v_t);
    Vec3 history = Vec3::Zero();
    ContactForce f;
    for (int i = 0; i < 2000; ++i) f = compute_contact(GetParam(), p, kin, history);
    const double cap = p.friction * f.normal_force_n;
    EXPECT_NEAR(f.tangential_force_n.norm(), cap, 1e-12 * cap);
    EXPECT_NEAR(f.tangential_force_n.normalized().dot(-v_t.normalized()), 1.0, 1e-12);
    EXPECT_NEAR(k_t(p, kin) * history.norm(), cap, 1e-9 * cap);
    EXPECT_NEAR(f.tangential_force_n.dot(kin.normal), 0.0, 1e-18);
}

// The contact frame turns (grains roll): the stored spring is rotated into the new tangent plane, length kept.
TEST_P(TangentialPerLaw, HistoryIsRotatedIntoTheCurrentTangentPlane) {
    const MaterialPair p = pair();
    auto kin = kinematics(2e-6, Vec3::Zero());
    const double angle = 0.2;
    kin.normal = Vec3(std::sin(angle), 0.0, std::cos(angle));
    Vec3 history(4e-8, 1e-8, 0.0);  // tangent to the old normal (z)
    const double length = history.norm();
    const ContactForce f = compute_contact(GetParam(), p, kin, history);
    EXPECT_NEAR(history.dot(kin.normal), 0.0, 1e-22);
    EXPECT_NEAR(history.norm(), length, 1e-15 * length);
    EXPECT_NEAR(f.tangential_force_n.dot(kin.normal), 0.0, 1e-15 * f.tangential_force_n.norm());
}

// Rolling resistance: |M| = mu_r R* F_n against the rolling part of omega_i - omega_j; twisting ignored; off at 0.
TEST_P(TangentialPerLaw, RollingTorqueOpposesRelativeRolling) {
    MaterialPair p = pair();
    EXPECT_NEAR(p.rolling_friction, 0.1, 1e-15);
    Vec3 history = Vec3::Zero();
    const auto kin = kinematics(2e-6, Vec3::Zero(), Vec3(0.0, 3.0, 7.0));  // rolling about y, twisting about z
    const ContactForce f = compute_contact(GetParam(), p, kin, history);
    const double magnitude = p.rolling_friction * kin.r_eff_m * f.normal_force_n;
    EXPECT_GT(magnitude, 0.0);
    EXPECT_TRUE(f.rolling_torque_on_i_nm.isApprox(Vec3(0.0, -magnitude, 0.0), 1e-12));

    Vec3 h2 = Vec3::Zero();
    const auto twist_only = kinematics(2e-6, Vec3::Zero(), Vec3(0.0, 0.0, 7.0));
    EXPECT_EQ(compute_contact(GetParam(), p, twist_only, h2).rolling_torque_on_i_nm, Vec3::Zero());
    p.rolling_friction = 0.0;
    EXPECT_EQ(compute_contact(GetParam(), p, kin, h2).rolling_torque_on_i_nm, Vec3::Zero());
}

// No tensile force: fast separation at a small overlap clips F_n to 0, and with it friction and rolling.
TEST_P(TangentialPerLaw, NormalForceIsClippedAtZero) {
    const MaterialPair p = pair();
    Vec3 history(1e-8, 0.0, 0.0);
    const auto kin = kinematics(1e-9, Vec3(0.01, 0.0, 5.0), Vec3(0.0, 1.0, 0.0));
    const ContactForce f = compute_contact(GetParam(), p, kin, history);
    EXPECT_EQ(f.normal_force_n, 0.0);
    EXPECT_EQ(f.tangential_force_n, Vec3::Zero());
    EXPECT_EQ(f.force_on_i_n, Vec3::Zero());
    EXPECT_EQ(f.rolling_torque_on_i_nm, Vec3::Zero());
    EXPECT_EQ(history, Vec3::Zero());
}

// Run-time dispatch gives the same result as the law called directly (the world's templated path).
TEST_P(TangentialPerLaw, DispatchMatchesDirectCall) {
    const MaterialPair p = pair();
    const auto kin = kinematics(3e-6, Vec3(0.02, -0.01, -0.3), Vec3(1.0, 2.0, 0.5));
    Vec3 h1(1e-8, 2e-8, 0.0), h2 = h1;
    const ContactForce a = compute_contact(GetParam(), p, kin, h1);
    const ContactForce b = with_contact_law(GetParam(), [&](auto law) { return decltype(law)::compute(p, kin, h2); });
    EXPECT_EQ(a.force_on_i_n, b.force_on_i_n);
    EXPECT_EQ(a.rolling_torque_on_i_nm, b.rolling_torque_on_i_nm);
    EXPECT_EQ(h1, h2);
}

INSTANTIATE_TEST_SUITE_P(Laws, TangentialPerLaw,
                         ::testing::Values(ContactModel::linear_spring_dashpot, ContactModel::hertz_mindlin),
                         [](const auto& param_info) { return contact_model_name(param_info.param); });

// Hertz normal force by hand: 4/3 E* sqrt(R*) delta^1.5 (no damping at zero normal speed).
TEST(HertzMindlinLaw, NormalForceIsHertzAtRest) {
    const MaterialPair p = combine_materials(grain_material(), grain_material(), ContactModel::hertz_mindlin);
    Vec3 history = Vec3::Zero();
    const auto kin = kinematics(4e-6, Vec3::Zero());
    const ContactForce f = HertzMindlin::compute(p, kin, history);
    const double expected = 4.0 / 3.0 * p.effective_youngs_modulus_pa * std::sqrt(5e-4) * std::pow(4e-6, 1.5);
    EXPECT_NEAR(f.normal_force_n, expected, 1e-12 * expected);
}

// Effective moduli (Hertz / Mindlin) and the geometric-mean mixing of the other coefficients.
TEST(CombineMaterials, EffectiveModuliAndMixing) {
    const Material a{2500.0, 7e10, 0.22, 0.9, 0.3, 0.04};
    const Material b{7800.0, 2e11, 0.30, 0.4, 0.5, 0.01};
    const MaterialPair aa = combine_materials(a, a, ContactModel::hertz_mindlin);
    EXPECT_NEAR(aa.effective_youngs_modulus_pa, 7e10 / (2.0 * (1.0 - 0.22 * 0.22)), 1.0);
    EXPECT_NEAR(aa.effective_shear_modulus_pa, a.shear_modulus_pa() / (2.0 * (2.0 - 0.22)), 1.0);
    const MaterialPair ab = combine_materials(a, b, ContactModel::linear_spring_dashpot);
    EXPECT_NEAR(1.0 / ab.effective_youngs_modulus_pa, (1.0 - 0.0484) / 7e10 + (1.0 - 0.09) / 2e11, 1e-25);
    EXPECT_NEAR(ab.restitution, std::sqrt(0.9 * 0.4), 1e-15);
    EXPECT_NEAR(ab.friction, std::sqrt(0.3 * 0.5), 1e-15);
    EXPECT_NEAR(ab.rolling_friction, std::sqrt(0.04 * 0.01), 1e-15);
    // linear tangential ratio: 4 G*/E* = 2(1 - nu)/(2 - nu) for equal materials
    const MaterialPair aa_lin = combine_materials(a, a, ContactModel::linear_spring_dashpot);
    EXPECT_NEAR(aa_lin.tangential_to_normal_stiffness_ratio, 2.0 * (1.0 - 0.22) / (2.0 - 0.22), 1e-14);
    EXPECT_EQ(aa_lin.model, ContactModel::linear_spring_dashpot);
    EXPECT_THROW(combine_materials(a, b, ContactModel::hertz_mindlin, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vtap
