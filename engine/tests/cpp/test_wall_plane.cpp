// PlaneWall: hand-computed overlaps, normals and contact points.
#include <gtest/gtest.h>

#include <limits>

#include "vtap/walls/plane_wall.hpp"

namespace vtap {
namespace {

TEST(PlaneWall, CeilingWithUnnormalisedNormal) {
    const PlaneWall ceiling(Vec3(0.0, 0.0, 0.1), Vec3(0.0, 0.0, -2.0));
    EXPECT_EQ(ceiling.num_features(), 1);
    EXPECT_TRUE(ceiling.normal().isApprox(Vec3(0.0, 0.0, -1.0)));
    WallContact c[2];
    ASSERT_EQ(ceiling.find_contacts(Vec3(1.0, 2.0, 0.0995), 1e-3, c, 2), 1);
    EXPECT_EQ(c[0].feature, 0);
    EXPECT_NEAR(c[0].overlap_m, 5e-4, 1e-15);
    EXPECT_TRUE(c[0].normal.isApprox(Vec3(0.0, 0.0, -1.0)));
    EXPECT_TRUE(c[0].point_m.isApprox(Vec3(1.0, 2.0, 0.1)));
}

TEST(PlaneWall, TiltedPlaneAndHalfSpaceBehaviour) {
    const Vec3 n = Vec3(1.0, 1.0, 0.0).normalized();
    const PlaneWall wall(Vec3(0.5, 0.0, 0.0), Vec3(1.0, 1.0, 0.0));
    WallContact c[1];
    const Vec3 foot(0.5, 0.0, 0.3);
    ASSERT_EQ(wall.find_contacts(foot + 0.7e-3 * n, 1e-3, c, 1), 1);
    EXPECT_NEAR(c[0].overlap_m, 0.3e-3, 1e-15);
    EXPECT_TRUE(c[0].normal.isApprox(n, 1e-15));
    EXPECT_TRUE(c[0].point_m.isApprox(foot, 1e-15));
    // centre behind the plane: still pushed out (the plane bounds a solid half-space)
    ASSERT_EQ(wall.find_contacts(foot - 0.2e-3 * n, 1e-3, c, 1), 1);
    EXPECT_NEAR(c[0].overlap_m, 1.2e-3, 1e-15);
    // clear, just touching, and no room in the output
    EXPECT_EQ(wall.find_contacts(foot + 1.5e-3 * n, 1e-3, c, 1), 0);
    EXPECT_EQ(wall.find_contacts(foot + 1e-3 * n, 1e-3, c, 1), 0);
    EXPECT_EQ(wall.find_contacts(foot, 1e-3, c, 0), 0);
}

TEST(PlaneWall, RejectsDegenerateInput) {
    EXPECT_THROW(PlaneWall(Vec3::Zero(), Vec3::Zero()), std::invalid_argument);
    EXPECT_THROW(PlaneWall(Vec3::Zero(), Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), 1.0)),
                 std::invalid_argument);
    EXPECT_THROW(PlaneWall(Vec3(0.0, 0.0, std::numeric_limits<double>::infinity()), Vec3::UnitZ()),
                 std::invalid_argument);
}

}  // namespace
}  // namespace vtap
