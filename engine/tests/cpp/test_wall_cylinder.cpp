// CylinderWall: each feature, the corners and rims, clear positions, continuity across feature boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "vtap/walls/cylinder_wall.hpp"

namespace vtap {
namespace {

constexpr double kR = 0.02, kH = 0.05, kGrain = 1e-3;

struct Found {
    int n;
    WallContact c[8];
};

Found contacts(const Wall& w, const Vec3& centre, double radius = kGrain) {
    Found f{};
    f.n = w.find_contacts(centre, radius, f.c, 8);
    return f;
}

void expect_contact(const WallContact& c, int feature, double overlap, const Vec3& normal, const Vec3& point) {
    EXPECT_EQ(c.feature, feature);
    EXPECT_NEAR(c.overlap_m, overlap, 1e-12);
    EXPECT_TRUE(c.normal.isApprox(normal.normalized(), 1e-12)) << c.normal.transpose();
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-15);
    EXPECT_TRUE(c.point_m.isApprox(point, 1e-12)) << c.point_m.transpose();
}

TEST(CylinderWall, ClearInsideHasNoContact) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    EXPECT_EQ(cyl.num_features(), 4);
    EXPECT_EQ(contacts(cyl, Vec3(0.005, 0.0, 0.01)).n, 0);
    EXPECT_EQ(contacts(cyl, Vec3(0.0, 0.0, 0.02)).n, 0);  // on the axis
    EXPECT_EQ(contacts(cyl, Vec3(0.0189, 0.0, 0.0011)).n, 0);  // near the corner, clear of both faces
}

TEST(CylinderWall, LateralSurfaceAtAnyAzimuth) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    const double a = 0.5;  // rad
    const Vec3 u(std::cos(a), std::sin(a), 0.0);
    const Found f = contacts(cyl, 0.0195 * u + Vec3(0.0, 0.0, 0.02));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::lateral, 5e-4, -u, kR * u + Vec3(0.0, 0.0, 0.02));
}

// A centre exactly on the shell has no direction to the wall: the face's inward normal is used (deterministic).
TEST(CylinderWall, CentreOnTheShellUsesTheFaceNormal) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    const Found f = contacts(cyl, Vec3(0.0, kR, 0.02));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::lateral, kGrain, -Vec3::UnitY(), Vec3(0.0, kR, 0.02));
}

TEST(CylinderWall, BottomDisc) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    const Found f = contacts(cyl, Vec3(0.01, 0.005, 0.0008));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::bottom_disc, 2e-4, Vec3::UnitZ(), Vec3(0.01, 0.005, 0.0));
    // on the axis too
    const Found g = contacts(cyl, Vec3(0.0, 0.0, 0.0006));
    ASSERT_EQ(g.n, 1);
    expect_contact(g.c[0], CylinderWall::bottom_disc, 4e-4, Vec3::UnitZ(), Vec3(0.0, 0.0, 0.0));
}

// A grain in the inside bottom corner touches exactly the side and the bottom, not the rim as well.
TEST(CylinderWall, InsideCornerGivesSideAndBottomOnly) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    const Found f = contacts(cyl, Vec3(0.0, -0.0195, 0.0008));
    ASSERT_EQ(f.n, 2);
    expect_contact(f.c[0], CylinderWall::bottom_disc, 2e-4, Vec3::UnitZ(), Vec3(0.0, -0.0195, 0.0));
    expect_contact(f.c[1], CylinderWall::lateral, 5e-4, Vec3::UnitY(), Vec3(0.0, -kR, 0.0008));
    // buffer limit respected
    WallContact one[1];
    EXPECT_EQ(cyl.find_contacts(Vec3(0.0, -0.0195, 0.0008), kGrain, one, 1), 1);
}

TEST(CylinderWall, TopRimFromAboveInsideAndOutside) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    // from outside and above: distance sqrt(0.3^2 + 0.6^2) mm
    Found f = contacts(cyl, Vec3(0.0203, 0.0, 0.0506));
    ASSERT_EQ(f.n, 1);
    const double d = std::sqrt(0.0003 * 0.0003 + 0.0006 * 0.0006);
    expect_contact(f.c[0], CylinderWall::top_rim, kGrain - d, Vec3(0.0003, 0.0, 0.0006), Vec3(kR, 0.0, kH));
    // from inside and above
    f = contacts(cyl, Vec3(0.0196, 0.0, 0.0504));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::top_rim, kGrain - std::sqrt(2.0) * 4e-4, Vec3(-1.0, 0.0, 1.0),
                   Vec3(kR, 0.0, kH));
    // straight above the rim
    f = contacts(cyl, Vec3(kR, 0.0, kH + 7e-4));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::top_rim, 3e-4, Vec3::UnitZ(), Vec3(kR, 0.0, kH));
    // well above: clear
    EXPECT_EQ(contacts(cyl, Vec3(0.0196, 0.0, 0.0515)).n, 0);
}

// The shell is two-sided: a grain outside is pushed outwards, never sucked through.
TEST(CylinderWall, OutsideGrainsArePushedOutwards) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    Found f = contacts(cyl, Vec3(0.0206, 0.0, 0.02));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::lateral, 4e-4, Vec3::UnitX(), Vec3(kR, 0.0, 0.02));
    // below the floor, inside the radius, near the corner: the disc only (the rim is not nearer)
    f = contacts(cyl, Vec3(0.0196, 0.0, -0.0003));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::bottom_disc, 7e-4, -Vec3::UnitZ(), Vec3(0.0196, 0.0, 0.0));
    // outside below the corner: the bottom rim edge alone, distance 0.5 mm
    f = contacts(cyl, Vec3(0.0204, 0.0, -0.0003));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], CylinderWall::bottom_rim, 5e-4, Vec3(0.8, 0.0, -0.6), Vec3(kR, 0.0, 0.0));
}

TEST(CylinderWall, OpenBottomHasNoDiscButARim) {
    const CylinderWall tube(kR, 0.0, kH, false);
    EXPECT_EQ(contacts(tube, Vec3(0.01, 0.0, 0.0005)).n, 0);
    Found f = contacts(tube, Vec3(0.0195, 0.0, 0.0008));
    ASSERT_EQ(f.n, 1);
    EXPECT_EQ(f.c[0].feature, CylinderWall::lateral);
    f = contacts(tube, Vec3(0.0195, 0.0, -0.0003));
    ASSERT_EQ(f.n, 1);
    const double d = std::sqrt(0.0005 * 0.0005 + 0.0003 * 0.0003);
    expect_contact(f.c[0], CylinderWall::bottom_rim, kGrain - d, Vec3(-0.0005, 0.0, -0.0003), Vec3(kR, 0.0, 0.0));
}

TEST(CylinderWall, OffsetAxisAndBottom) {
    const CylinderWall cyl(kR, 0.1, kH, true, 0.3, -0.2);
    const Found f = contacts(cyl, Vec3(0.3, -0.2 + 0.0195, 0.1008));
    ASSERT_EQ(f.n, 2);
    expect_contact(f.c[0], CylinderWall::bottom_disc, 2e-4, Vec3::UnitZ(), Vec3(0.3, -0.2 + 0.0195, 0.1));
    expect_contact(f.c[1], CylinderWall::lateral, 5e-4, -Vec3::UnitY(), Vec3(0.3, -0.2 + kR, 0.1008));
}

// Sliding a grain past the top rim and around the outside of the bottom corner: the deepest overlap changes
// continuously (no gap, no jump where one feature hands over to the next).
TEST(CylinderWall, OverlapIsContinuousAcrossFeatureBoundaries) {
    const CylinderWall cyl(kR, 0.0, kH, true);
    auto deepest = [&](const Vec3& c) {
        const Found f = contacts(cyl, c);
        double best = 0.0;
        for (int i = 0; i < f.n; ++i) best = std::max(best, f.c[i].overlap_m);
        return best;
    };
    const int n = 2000;
    double previous = deepest(Vec3(0.0195, 0.0, kH - 1e-3));
    for (int i = 1; i <= n; ++i) {  // inside, past the top rim
        const double now = deepest(Vec3(0.0195, 0.0, kH - 1e-3 + 2e-3 * i / n));
        EXPECT_LT(std::abs(now - previous), 2e-6) << i;
        previous = now;
    }
    previous = deepest(Vec3(0.0205, 0.0, 2e-3));
    for (int i = 1; i <= n; ++i) {  // outside, down past the bottom rim and under the floor
        const double t = static_cast<double>(i) / n;
        const Vec3 c = t < 0.5 ? Vec3(0.0205, 0.0, 2e-3 - 5e-3 * t) : Vec3(0.0205 - 0.004 * (t - 0.5), 0.0, -5e-4);
        const double now = deepest(c);
        EXPECT_LT(std::abs(now - previous), 2e-6) << i;
        previous = now;
    }
}

TEST(CylinderWall, RejectsBadDimensions) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    try {
        CylinderWall(0.0, 0.0, kH, true);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("radius_m = 0"), std::string::npos) << e.what();
    }
    EXPECT_THROW(CylinderWall(kR, 0.0, -1.0, true), std::invalid_argument);
    EXPECT_THROW(CylinderWall(kR, nan, kH, true), std::invalid_argument);
    EXPECT_THROW(CylinderWall(kR, 0.0, kH, true, nan, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vtap
