// ContainerTrajectory: cubic Hermite through (t, z, vz) knots, hold outside, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "vtap/container_trajectory.hpp"

namespace vtap {
namespace {

// One tap: rise 3 mm, fall back, with a non-zero velocity at an inner knot.
ContainerTrajectory tap() { return ContainerTrajectory({0.0, 0.05, 0.1, 0.2}, {0.0, 0.003, 0.001, 0.0}, {0.0, 0.0, -0.05, 0.0}); }

TEST(ContainerTrajectory, ReproducesKnotsAndVelocities) {
    const ContainerTrajectory traj = tap();
    for (std::size_t i = 0; i < traj.num_knots(); ++i) {
        const double t = traj.knot_times_s()[i];
        EXPECT_NEAR(traj.offset_m(t).z(), traj.knot_positions_m()[i], 1e-15) << i;
        EXPECT_NEAR(traj.velocity_mps(t).z(), traj.knot_velocities_mps()[i], 1e-13) << i;
        EXPECT_EQ(traj.offset_m(t).x(), 0.0);
        EXPECT_EQ(traj.offset_m(t).y(), 0.0);
    }
}

TEST(ContainerTrajectory, HermiteCubicBetweenKnots) {
    const ContainerTrajectory traj = tap();
    // segment [0.05, 0.1]: z0 = 3 mm, v0 = 0, z1 = 1 mm, v1 = -0.05; at s = 1/2:
    // z = (z0 + z1)/2 + h (v0 - v1)/8 = 2 mm + 0.05 * 0.05 / 8
    EXPECT_NEAR(traj.offset_m(0.075).z(), 0.002 + 0.05 * 0.05 / 8.0, 1e-15);
    // velocity and acceleration are the derivatives of the position (central differences)
    for (double t : {0.01, 0.07, 0.13, 0.19}) {
        const double h = 1e-6;
        EXPECT_NEAR(traj.velocity_mps(t).z(), (traj.offset_m(t + h).z() - traj.offset_m(t - h).z()) / (2 * h), 1e-8);
        EXPECT_NEAR(traj.acceleration_mps2(t).z(),
                    (traj.velocity_mps(t + h).z() - traj.velocity_mps(t - h).z()) / (2 * h), 1e-5);
    }
    // a cubic is reproduced exactly: knots sampled from z = t^3 - t
    const ContainerTrajectory cubic({-1.0, 0.5, 2.0}, {0.0, -0.375, 6.0}, {2.0, -0.25, 11.0});
    for (double t : {-0.7, 0.1, 1.3}) {
        EXPECT_NEAR(cubic.offset_m(t).z(), t * t * t - t, 1e-13);
        EXPECT_NEAR(cubic.velocity_mps(t).z(), 3 * t * t - 1, 1e-13);
        EXPECT_NEAR(cubic.acceleration_mps2(t).z(), 6 * t, 1e-12);
    }
}

TEST(ContainerTrajectory, HoldsOutsideTheKnots) {
    const ContainerTrajectory traj({1.0, 2.0}, {0.004, -0.002}, {0.3, 0.1});
    EXPECT_EQ(traj.offset_m(0.5).z(), 0.004);
    EXPECT_EQ(traj.velocity_mps(0.5), Vec3::Zero());
    EXPECT_EQ(traj.offset_m(7.0).z(), -0.002);
    EXPECT_EQ(traj.velocity_mps(7.0), Vec3::Zero());
    EXPECT_EQ(traj.acceleration_mps2(7.0), Vec3::Zero());
    // no knots: at rest at 0; one knot: held there
    const ContainerTrajectory none;
    EXPECT_EQ(none.offset_m(3.0), Vec3::Zero());
    const ContainerTrajectory one({0.0}, {0.01}, {0.5});
    EXPECT_EQ(one.offset_m(-1.0).z(), 0.01);
    EXPECT_EQ(one.offset_m(1.0).z(), 0.01);
    EXPECT_EQ(one.velocity_mps(0.0), Vec3::Zero());
}

void expect_error(std::vector<double> t, std::vector<double> z, std::vector<double> v, const std::string& needle) {
    ContainerTrajectory traj = tap();
    try {
        traj.set_knots(t, z, v);
        FAIL() << "no exception for " << needle;
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(traj.num_knots(), 4u);  // the old knots are kept
}

TEST(ContainerTrajectory, RejectsBadKnots) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expect_error({0.0, 0.1, 0.1}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, "t_s[2] = 0.10000000000000001 is not greater");
    expect_error({0.0, -0.1}, {0.0, 0.0}, {0.0, 0.0}, "strictly increasing");
    expect_error({0.0, 0.1}, {0.0}, {0.0, 0.0}, "same length");
    expect_error({}, {}, {}, "at least 1 knot");
    expect_error({0.0, 0.1}, {0.0, nan}, {0.0, 0.0}, "z_m[1]");
    expect_error({0.0, 0.1}, {0.0, 0.0}, {std::numeric_limits<double>::infinity(), 0.0}, "vz_mps[0]");
    expect_error({nan, 0.1}, {0.0, 0.0}, {0.0, 0.0}, "t_s[0]");
}

}  // namespace
}  // namespace vtap
