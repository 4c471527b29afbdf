// ConeWall: funnel surface, orifice and top rims, inverted cone (lower hourglass half), closed tip, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "vtap/walls/cone_wall.hpp"

namespace vtap {
namespace {

constexpr double kGrain = 1e-3;

struct Found {
    int n;
    WallContact c[4];
};

Found contacts(const Wall& w, const Vec3& centre) {
    Found f{};
    f.n = w.find_contacts(centre, kGrain, f.c, 4);
    return f;
}

void expect_contact(const WallContact& c, int feature, double overlap, const Vec3& normal, const Vec3& point) {
    EXPECT_EQ(c.feature, feature);
    EXPECT_NEAR(c.overlap_m, overlap, 1e-12);
    EXPECT_TRUE(c.normal.isApprox(normal.normalized(), 1e-12)) << c.normal.transpose();
    EXPECT_TRUE(c.point_m.isApprox(point, 1e-12)) << c.point_m.transpose();
}

// Funnel: orifice radius 3 mm at z = 0, 18 mm at z = 30 mm; the generator rises 2 in z per 1 in rho, so the inward
// unit normal is (-2, 1)/sqrt 5 in (rho, z).
const ConeWall funnel(0.0, 0.003, 0.03, 0.018);

TEST(ConeWall, FunnelSurface) {
    EXPECT_EQ(funnel.num_features(), 3);
    const double a = 2.0;  // azimuth, rad
    const Vec3 u(std::cos(a), std::sin(a), 0.0);
    const Vec3 foot = 0.008 * u + Vec3(0.0, 0.0, 0.01);  // rho = 3 + 10/2 mm at z = 10 mm
    const Vec3 n_in = (-2.0 * u + Vec3::UnitZ()).normalized();
    Found f = contacts(funnel, foot + 0.8e-3 * n_in);
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::surface, 2e-4, n_in, foot);
    // outside the funnel: pushed outwards
    f = contacts(funnel, foot - 0.6e-3 * n_in);
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::surface, 4e-4, -n_in, foot);
    // on the axis at mid height: far from the wall
    EXPECT_EQ(contacts(funnel, Vec3(0.0, 0.0, 0.015)).n, 0);
    // falling through the orifice on the axis (grain radius 1 mm < orifice 3 mm)
    EXPECT_EQ(contacts(funnel, Vec3(0.0, 0.0, 0.0)).n, 0);
}

TEST(ConeWall, OrificeAndTopRims) {
    // just below the orifice rim, inside: distance 0.5 mm along (-0.6, -0.8)
    Found f = contacts(funnel, Vec3(0.0027, 0.0, -0.0004));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::bottom_rim, 5e-4, Vec3(-0.6, 0.0, -0.8), Vec3(0.003, 0.0, 0.0));
    // above the top rim
    f = contacts(funnel, Vec3(0.0, 0.018, 0.0307));
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::top_rim, 3e-4, Vec3::UnitZ(), Vec3(0.0, 0.018, 0.03));
}

// Lower half of an hourglass: wide at the bottom, neck at the top; the mirror image of the funnel in z.
TEST(ConeWall, InvertedConeMirrorsTheFunnel) {
    const ConeWall lower(0.0, 0.018, 0.03, 0.003);
    const Vec3 foot(0.008, 0.0, 0.02);
    const Vec3 n_in = Vec3(-2.0, 0.0, -1.0).normalized();
    Found f = contacts(lower, foot + 0.8e-3 * n_in);
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::surface, 2e-4, n_in, foot);
    f = contacts(lower, Vec3(0.0027, 0.0, 0.0304));  // just above the neck rim, inside
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::top_rim, 5e-4, Vec3(-0.6, 0.0, 0.8), Vec3(0.003, 0.0, 0.03));
}

// radius_bottom = 0: a closed conical bottom; the tip has no rim feature.
TEST(ConeWall, ClosedTip) {
    const ConeWall cup(0.0, 0.0, 0.01, 0.01);  // 45 degrees
    const Found f = contacts(cup, Vec3(0.0, 0.0, 0.0008));
    ASSERT_EQ(f.n, 1);
    const double d = std::sqrt(2.0) * 0.0004;  // nearest point (0.4, 0.4) mm on the generator
    expect_contact(f.c[0], ConeWall::surface, kGrain - d, Vec3(-1.0, 0.0, 1.0), Vec3(0.0004, 0.0, 0.0004));
    // below the tip: the surface's end on the axis, not a rim
    const Found g = contacts(cup, Vec3(0.0, 0.0, -0.0005));
    ASSERT_EQ(g.n, 1);
    expect_contact(g.c[0], ConeWall::surface, 5e-4, -Vec3::UnitZ(), Vec3(0.0, 0.0, 0.0));
}

TEST(ConeWall, OffsetAxis) {
    const ConeWall shifted(0.0, 0.003, 0.03, 0.018, -0.05, 0.07);
    const Vec3 foot(-0.05 + 0.008, 0.07, 0.01);
    const Vec3 n_in = Vec3(-2.0, 0.0, 1.0).normalized();
    const Found f = contacts(shifted, foot + 0.8e-3 * n_in);
    ASSERT_EQ(f.n, 1);
    expect_contact(f.c[0], ConeWall::surface, 2e-4, n_in, foot);
}

TEST(ConeWall, RejectsBadGeometry) {
    try {
        ConeWall(0.03, 0.003, 0.0, 0.018);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("z_top_m = 0"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ConeWall(0.0, -0.001, 0.03, 0.018), std::invalid_argument);
    EXPECT_THROW(ConeWall(0.0, 0.0, 0.03, 0.0), std::invalid_argument);
    EXPECT_THROW(ConeWall(0.0, 0.003, std::numeric_limits<double>::infinity(), 0.018), std::invalid_argument);
}

}  // namespace
}  // namespace vtap
