// Walls of revolution against a brute-force oracle: for random sphere centres near the shell, the deepest reported
// overlap equals r minus the true distance to the surface (a plain point-to-polyline distance in the meridian
// plane, no feature logic), every feature is reported at most once, no two contacts share a point (no double
// counting at rims) and every contact's point lies on the surface at the reported distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "vtap/walls/cone_wall.hpp"
#include "vtap/walls/cylinder_wall.hpp"

namespace vtap {
namespace {

struct P2 {
    double rho, z;
};

double distance_to_polyline(const std::vector<P2>& poly, double rho, double z) {
    double best = 1e300;
    for (std::size_t k = 0; k + 1 < poly.size(); ++k) {
        const double dr = poly[k + 1].rho - poly[k].rho, dz = poly[k + 1].z - poly[k].z;
        double t = ((rho - poly[k].rho) * dr + (z - poly[k].z) * dz) / (dr * dr + dz * dz);
        t = std::clamp(t, 0.0, 1.0);
        best = std::min(best, std::hypot(rho - (poly[k].rho + t * dr), z - (poly[k].z + t * dz)));
    }
    return best;
}

void check_against_oracle(const Wall& wall, const std::vector<P2>& poly, double ax, double ay, double rho_max,
                          double z_lo, double z_hi) {
    std::mt19937_64 gen(12345);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double r = 1e-3;
    int touching = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const double phi = 2.0 * 3.14159265358979 * u01(gen);
        const double rho = rho_max * u01(gen);
        const double z = z_lo + (z_hi - z_lo) * u01(gen);
        const Vec3 c(ax + rho * std::cos(phi), ay + rho * std::sin(phi), z);
        WallContact out[8];
        const int n = wall.find_contacts(c, r, out, 8);
        const double truth = distance_to_polyline(poly, rho, z);
        double deepest = 0.0;
        for (int i = 0; i < n; ++i) {
            deepest = std::max(deepest, out[i].overlap_m);
            EXPECT_GT(out[i].overlap_m, 0.0);
            EXPECT_NEAR(out[i].normal.norm(), 1.0, 1e-12);
            // the contact point is at distance r - overlap from the centre, along the normal
            EXPECT_TRUE((c - out[i].point_m).isApprox((r - out[i].overlap_m) * out[i].normal, 1e-9));
            // and lies on the surface
            const double p_rho = std::hypot(out[i].point_m.x() - ax, out[i].point_m.y() - ay);
            EXPECT_LT(distance_to_polyline(poly, p_rho, out[i].point_m.z()), 1e-12);
            for (int j = 0; j < i; ++j) {
                EXPECT_NE(out[i].feature, out[j].feature);
                EXPECT_GT((out[i].point_m - out[j].point_m).norm(), 1e-12);
            }
        }
        if (truth < r) {
            ++touching;
            ASSERT_GT(n, 0) << "missed contact at rho " << rho << " z " << z;
            EXPECT_NEAR(deepest, r - truth, 1e-12) << "rho " << rho << " z " << z;
        } else {
            EXPECT_EQ(n, 0) << "rho " << rho << " z " << z;
        }
    }
    EXPECT_GT(touching, 2000);  // the sampling really exercises contacts
}

TEST(WallOracle, ClosedCylinder) {
    const double R = 0.004, H = 0.006;
    const CylinderWall cyl(R, 0.001, H, true, 0.01, -0.02);
    check_against_oracle(cyl, {{0.0, 0.001}, {R, 0.001}, {R, 0.001 + H}}, 0.01, -0.02, R + 2e-3, -1e-3, H + 3e-3);
}

TEST(WallOracle, OpenTube) {
    const double R = 0.004, H = 0.006;
    const CylinderWall tube(R, 0.0, H, false);
    check_against_oracle(tube, {{R, 0.0}, {R, H}}, 0.0, 0.0, R + 2e-3, -2e-3, H + 2e-3);
}

TEST(WallOracle, FunnelAndInvertedCone) {
    const ConeWall funnel(0.0, 0.002, 0.006, 0.005);
    check_against_oracle(funnel, {{0.002, 0.0}, {0.005, 0.006}}, 0.0, 0.0, 0.007, -2e-3, 8e-3);
    const ConeWall lower(0.0, 0.005, 0.006, 0.002, 0.03, 0.0);
    check_against_oracle(lower, {{0.005, 0.0}, {0.002, 0.006}}, 0.03, 0.0, 0.007, -2e-3, 8e-3);
}

}  // namespace
}  // namespace vtap
