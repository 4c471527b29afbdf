// Exact volumes: sphere–slab caps, disc–disc lenses, sphere ∩ cylinder ∩ slab against closed forms and against an
// independent long-double tanh–sinh reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vtap/measure/sphere_volume.hpp"
#include "vtap/rng.hpp"

using namespace vtap::measure;

namespace {

constexpr double kPi = 3.14159265358979323846;
double ball(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// ---- independent reference: lens area by the acos formula, tanh–sinh quadrature in long double -----------------
long double ref_lens_area(long double r1, long double r2, long double d) {
    if (r1 <= 0 || d >= r1 + r2) return 0;
    if (d <= std::fabs(r1 - r2)) return 3.14159265358979323846264338327950288L * std::pow(std::min(r1, r2), 2);
    const long double a1 = std::acos(std::clamp((d * d + r1 * r1 - r2 * r2) / (2 * d * r1), -1.0L, 1.0L));
    const long double a2 = std::acos(std::clamp((d * d + r2 * r2 - r1 * r1) / (2 * d * r2), -1.0L, 1.0L));
    const long double k = std::sqrt(std::max(0.0L, (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)));
    return r1 * r1 * a1 + r2 * r2 * a2 - 0.5L * k;
}

// tanh–sinh on [a, b] with step h: double-exponential convergence even with algebraic endpoint singularities.
template <class F>
long double tanh_sinh(const F& f, long double a, long double b, long double h) {
    const long double half_pi = 1.57079632679489661923132169163975144L;
    const long double mid = 0.5L * (a + b), half = 0.5L * (b - a);
    long double sum = 0;
    for (long double t = -3.5L; t <= 3.5L + 1e-12L; t += h) {
        const long double u = half_pi * std::sinh(t);
        const long double cu = std::cosh(u);
        const long double w = half_pi * std::cosh(t) / (cu * cu);
        // distances to the ends computed without cancellation: 1 - tanh(u) = 2 / (1 + e^{2u})
        const long double to_b = 2.0L / (1.0L + std::exp(2.0L * u));
        const long double to_a = 2.0L / (1.0L + std::exp(-2.0L * u));
        const long double x = t < 0 ? a + half * to_a : b - half * to_b;
        if (x <= a || x >= b) continue;
        sum += w * f(x);
    }
    (void)mid;
    return sum * half * h;
}

long double ref_volume(double dx, double dy, double zc, double r, double R, double z0, double z1, long double h) {
    const long double d = std::hypot(static_cast<long double>(dx), static_cast<long double>(dy));
    std::vector<long double> cuts = {std::max<long double>(z0, zc - r), std::min<long double>(z1, zc + r)};
    if (cuts[1] <= cuts[0]) return 0;
    for (long double rho : {std::fabs(R - d), R + d}) {
        if (rho < r) {
            const long double s = std::sqrt(static_cast<long double>(r) * r - rho * rho);
            for (long double z : {zc - s, zc + s})
                if (z > cuts[0] && z < cuts[1]) cuts.push_back(z);
        }
    }
    // The equator too: when r is close to R + d the integrand has complex singularities next to it, which tanh–sinh
    // resolves well only near an end of its interval.
    if (zc > cuts[0] && zc < cuts[1]) cuts.push_back(zc);
    std::sort(cuts.begin(), cuts.end());
    long double v = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        auto area = [&](long double z) {
            const long double u = z - zc;
            return ref_lens_area(std::sqrt(std::max(0.0L, (r - u) * (r + u))), R, d);
        };
        v += tanh_sinh(area, cuts[k], cuts[k + 1], h);
    }
    return v;
}

}  // namespace

TEST(SphereSlabVolume, WholeHalfAndCap) {
    const double r = 0.7;
    EXPECT_NEAR(sphere_slab_volume(1.0, r, -5, 5), ball(r), 1e-15 * ball(r));
    EXPECT_NEAR(sphere_slab_volume(1.0, r, 1.0, 5), 0.5 * ball(r), 1e-15 * ball(r));
    const double h = 0.2;  // cap of height h: π h² (3r - h) / 3
    EXPECT_NEAR(sphere_slab_volume(1.0, r, 1.0 + r - h, 9), kPi * h * h * (3 * r - h) / 3, 1e-14 * ball(r));
    EXPECT_EQ(sphere_slab_volume(1.0, r, 2.0, 3.0), 0.0);
    EXPECT_EQ(sphere_slab_volume(1.0, r, 0.5, 0.5), 0.0);
}

TEST(SphereSlabVolume, ManySlabsSumToTheBall) {
    const double r = 1.3e-3, zc = 0.01234;
    for (int slabs : {3, 17, 1000}) {
        double sum = 0.0;
        const double z_lo = zc - 1.1 * r, dz = 2.2 * r / slabs;
        for (int k = 0; k < slabs; ++k) sum += sphere_slab_volume(zc, r, z_lo + k * dz, z_lo + (k + 1) * dz);
        EXPECT_NEAR(sum / ball(r), 1.0, 1e-13) << slabs << " slabs";
    }
}

TEST(SphereSlabVolume, RejectsBadInput) {
    EXPECT_THROW(sphere_slab_volume(0, -1, 0, 1), std::invalid_argument);
    EXPECT_THROW(sphere_slab_volume(0, 1, 1, 0), std::invalid_argument);
    EXPECT_THROW(sphere_slab_volume(NAN, 1, 0, 1), std::invalid_argument);
}

TEST(DiscIntersectionArea, ClosedFormCases) {
    EXPECT_EQ(disc_intersection_area(1, 1, 2.0), 0.0);
    EXPECT_NEAR(disc_intersection_area(0.3, 1, 0.5), kPi * 0.09, 1e-15);
    EXPECT_NEAR(disc_intersection_area(1, 0.3, 0.7), kPi * 0.09, 1e-15);
    // Two unit discs one radius apart: 2π/3 - √3/2.
    EXPECT_NEAR(disc_intersection_area(1, 1, 1), 2 * kPi / 3 - std::sqrt(3.0) / 2, 1e-15);
    // Two equal discs whose circles pass through each other's centre... and symmetry in the radii.
    EXPECT_NEAR(disc_intersection_area(0.4, 1.1, 1.2), disc_intersection_area(1.1, 0.4, 1.2), 1e-16);
    // Continuous at internal and external tangency.
    EXPECT_NEAR(disc_intersection_area(0.3, 1, 0.7 - 1e-9), kPi * 0.09, 1e-12);
    EXPECT_NEAR(disc_intersection_area(0.3, 1, 0.7 + 1e-9), kPi * 0.09, 1e-9);
    EXPECT_NEAR(disc_intersection_area(0.3, 1, 1.3 - 1e-9), 0.0, 1e-12);
}

TEST(DiscIntersectionArea, AgreesWithAcosFormula) {
    vtap::Rng rng(3);
    for (int i = 0; i < 2000; ++i) {
        const double r1 = rng.uniform(0.01, 2), r2 = rng.uniform(0.01, 2);
        const double d = rng.uniform(std::abs(r1 - r2), r1 + r2);
        EXPECT_NEAR(disc_intersection_area(r1, r2, d), static_cast<double>(ref_lens_area(r1, r2, d)),
                    2e-15 * std::max(r1, r2) * std::max(r1, r2));
    }
}

TEST(SphereCylinderSlabVolume, FastPathsAndTrivialCases) {
    EXPECT_NEAR(sphere_cylinder_slab_volume(0.1, 0.2, 0, 0.5, 1.0, -1, 1), ball(0.5), 1e-15);
    EXPECT_NEAR(sphere_cylinder_slab_volume(0.1, 0.2, 0, 0.5, 1.0, 0, 1), 0.5 * ball(0.5), 1e-15);
    EXPECT_EQ(sphere_cylinder_slab_volume(1.6, 0.0, 0, 0.5, 1.0, -1, 1), 0.0);
    EXPECT_EQ(sphere_cylinder_slab_volume(0.0, 0.0, 0, 0.5, 1.0, 2, 3), 0.0);
    EXPECT_EQ(sphere_cylinder_slab_volume(0.0, 0.0, 0, 0.5, 0.0, -1, 1), 0.0);
    EXPECT_THROW(sphere_cylinder_slab_volume(0, 0, 0, 1, -1, 0, 1), std::invalid_argument);
    EXPECT_THROW(sphere_cylinder_slab_volume(0, 0, 0, 1, 1, 1, 0), std::invalid_argument);
    EXPECT_THROW(sphere_cylinder_slab_volume(INFINITY, 0, 0, 1, 1, 0, 1), std::invalid_argument);
}

TEST(SphereCylinderSlabVolume, VivianiWindowClosedForm) {
    // Sphere of radius a ∩ cylinder of radius a/2 through its centre (Viviani): (2/3)(π - 4/3) a³.
    const double a = 1.7;
    const double expected = 2.0 / 3.0 * (kPi - 4.0 / 3.0) * a * a * a;
    EXPECT_NEAR(sphere_cylinder_slab_volume(0.3 * a, 0.4 * a, 0.2, a, 0.5 * a, -10, 10) / expected, 1.0, 1e-13);
    // Upper half by symmetry.
    EXPECT_NEAR(sphere_cylinder_slab_volume(0.5 * a, 0.0, 0.2, a, 0.5 * a, 0.2, 10) / expected, 0.5, 1e-13);
}

TEST(SphereCylinderSlabVolume, CoaxialClosedForm) {
    // d = 0, R < r: a cylinder of height 2s plus two caps of height r - s, s = sqrt(r² - R²).
    const double r = 1.0, R = 0.6, s = std::sqrt(r * r - R * R);
    const double expected = kPi * R * R * 2 * s + 2 * kPi * std::pow(r - s, 2) * (3 * r - (r - s)) / 3;
    EXPECT_NEAR(sphere_cylinder_slab_volume(0, 0, 0, r, R, -2, 2) / expected, 1.0, 1e-14);
}

TEST(SphereCylinderSlabVolume, HalfOutsideAFlatWallIsHalf) {
    // Centre on the wall of a cylinder much larger than the sphere: the wall is a plane to O(r/R),
    // the inside part is (1/2 - 3 r / (16 R) + ...) of the ball; with r/R = 1e-6 that is 1/2 to 2e-7.
    const double r = 1e-3, R = 1e3;
    EXPECT_NEAR(sphere_cylinder_slab_volume(R, 0, 0, r, R, -1, 1) / ball(r), 0.5, 3e-7);
}

TEST(SphereCylinderSlabVolume, SlabsOfAStraddlingSphereSumToTheWhole) {
    double sum = 0;
    for (int k = 0; k < 60; ++k)
        sum += sphere_cylinder_slab_volume(0.7, 0.1, 0.05, 0.5, 1.0, -0.5 + k * 0.02, -0.48 + k * 0.02);
    EXPECT_NEAR(sum, sphere_cylinder_slab_volume(0.7, 0.1, 0.05, 0.5, 1.0, -1, 1), 1e-14 * ball(0.5));
}

TEST(SphereCylinderSlabVolume, MatchesIndependentReference) {
    // Random spheres cutting the wall, random slabs, including near-tangent and pole-on-wall configurations.
    vtap::Rng rng(2024);
    double worst = 0.0;
    for (int i = 0; i < 400; ++i) {
        const double R = 1.0;
        double r = i % 4 == 0 ? rng.uniform(1.0, 3.0) : rng.uniform(0.01, 1.0);  // some spheres larger than R
        double d;
        switch (i % 5) {
            case 0: d = R; break;                                  // poles on the wall
            case 1: d = R - r + 1e-7 * r; break;                   // barely poking out
            case 2: d = R + r - 1e-7 * r; break;                   // barely poking in
            default: d = rng.uniform(std::max(0.0, R - r), R + r);  // generic cut
        }
        if (i % 11 == 0) {  // sphere nearly containing the cylinder's section at its equator (r ≈ R + d)
            d = rng.uniform(0.05, 0.5);
            r = R + d + (i % 22 == 0 ? 1e-7 : -1e-7);
        }
        d = std::max(d, 0.0);
        const double angle = rng.uniform(0, 2 * kPi);
        const double zc = rng.uniform(-1, 1);
        double z0 = zc + rng.uniform(-1.2, 1.0) * r, z1 = z0 + rng.uniform(0.0, 2.5) * r;
        if (i % 7 == 0) { z0 = -1e9; z1 = 1e9; }
        const double v = sphere_cylinder_slab_volume(d * std::cos(angle), d * std::sin(angle), zc, r, R, z0, z1);
        const long double ref = ref_volume(d * std::cos(angle), d * std::sin(angle), zc, r, R, z0, z1, 1.0L / 256);
        const long double ref_coarse = ref_volume(d * std::cos(angle), d * std::sin(angle), zc, r, R, z0, z1, 1.0L / 128);
        const double scale = ball(r);
        ASSERT_LT(std::fabs(static_cast<double>(ref - ref_coarse)) / scale, 1e-14) << "reference not converged, case " << i;
        const double err = std::fabs(v - static_cast<double>(ref)) / scale;
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-12) << "case " << i << " d=" << d << " r=" << r << " z0=" << z0 << " z1=" << z1;
        if (ref > 1e-3 * scale) {
            EXPECT_LT(std::fabs(v / static_cast<double>(ref) - 1.0), 1e-10) << "case " << i;
        }
    }
    std::printf("worst |V - V_ref| / (4/3 pi r^3) over 400 configurations: %.2e\n", worst);
}
