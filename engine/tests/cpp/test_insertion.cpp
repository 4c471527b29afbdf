// Random sequential insertion: no overlaps (brute-force check), all inside, gaps respected, determinism, clear
// errors on impossible fills, and the 1e5-grain timing (printed, not asserted).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "vtap/insertion.hpp"
#include "vtap/psd.hpp"

using namespace vtap;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Smallest surface gap over all pairs (O(n²) on purpose: an oracle independent of the hash grid).
double min_pair_gap(const std::vector<double>& xyz, const std::vector<double>& radii) {
    double worst = INFINITY;
    for (std::size_t i = 0; i < radii.size(); ++i)
        for (std::size_t j = i + 1; j < radii.size(); ++j) {
            const double dx = xyz[3 * i] - xyz[3 * j], dy = xyz[3 * i + 1] - xyz[3 * j + 1],
                         dz = xyz[3 * i + 2] - xyz[3 * j + 2];
            worst = std::min(worst, std::sqrt(dx * dx + dy * dy + dz * dz) - radii[i] - radii[j]);
        }
    return worst;
}

std::vector<double> trimodal_radii(std::size_t n, std::uint64_t seed) {
    const auto psd = ParticleSizeDistribution::multimodal({3.5e-3, 0.5e-3, 0.1e-3}, {70, 20, 10}, {0.1, 0.1, 0.1});
    std::vector<double> r = psd.sample_count(n, seed);
    for (double& x : r) x *= 0.5;
    return r;
}

}  // namespace

TEST(Insertion, CylinderNoOverlapAllInsideDeterministic) {
    std::vector<double> radii;
    for (int i = 0; i < 3000; ++i) radii.push_back(i % 3 == 0 ? 1.5e-3 : 1e-3);
    const double R = 0.02, h = region_height_for_m(radii, R, 0.25);
    const CylinderRegion region{R, 0.01, 0.01 + h};
    const std::vector<double> xyz = place_without_overlap(radii, region, 9);
    ASSERT_EQ(xyz.size(), 3 * radii.size());
    EXPECT_GE(min_pair_gap(xyz, radii), 0.0);
    for (std::size_t i = 0; i < radii.size(); ++i) {
        EXPECT_LE(std::hypot(xyz[3 * i], xyz[3 * i + 1]) + radii[i], R * (1 + 1e-12));
        EXPECT_GE(xyz[3 * i + 2] - radii[i], region.z_min_m);
        EXPECT_LE(xyz[3 * i + 2] + radii[i], region.z_max_m);
    }
    EXPECT_EQ(xyz, place_without_overlap(radii, region, 9));
    EXPECT_NE(xyz, place_without_overlap(radii, region, 10));
}

TEST(Insertion, BoxTrimodalWithGap) {
    const std::vector<double> radii = trimodal_radii(4000, 1);
    const BoxRegion region{{-0.01, -0.01, 0.0}, {0.01, 0.01, 0.012}};
    InsertionOptions options;
    options.min_gap_m = 2e-5;
    const std::vector<double> xyz = place_without_overlap(radii, region, 2, options);
    EXPECT_GE(min_pair_gap(xyz, radii), options.min_gap_m * (1 - 1e-9));
    for (std::size_t i = 0; i < radii.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(xyz[3 * i + a] - radii[i], region.lo_m[a]);
            EXPECT_LE(xyz[3 * i + a] + radii[i], region.hi_m[a]);
        }
}

TEST(Insertion, ImpossibleFillsFailClearly) {
    std::vector<double> radii(2000, 1e-3);
    // Up front: the grains' volume is 0.6 of the region.
    const double solid = 2000 * 4.0 / 3.0 * kPi * 1e-9;
    const double R = 0.01, h_tight = solid / (0.6 * kPi * R * R);
    try {
        place_without_overlap(radii, CylinderRegion{R, 0.0, h_tight}, 1);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("make the region taller"), std::string::npos) << e.what();
    }
    // During placement: 0.45 is beyond what random insertion of equal spheres reaches.
    InsertionOptions few;
    few.max_attempts_per_grain = 200;
    try {
        place_without_overlap(radii, CylinderRegion{R, 0.0, solid / (0.45 * kPi * R * R)}, 1, few);
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("cannot place grain"), std::string::npos) << what;
        EXPECT_NE(what.find("of 2000"), std::string::npos) << what;
        EXPECT_NE(what.find("make the region taller"), std::string::npos) << what;
    }
    EXPECT_THROW(place_without_overlap({0.02}, CylinderRegion{0.01, 0.0, 1.0}, 1), std::invalid_argument);
    EXPECT_THROW(place_without_overlap({-1e-3}, CylinderRegion{0.01, 0.0, 1.0}, 1), std::invalid_argument);
    EXPECT_THROW(region_height_for_m({1e-3}, 0.01, 0.9), std::invalid_argument);
}

TEST(Insertion, HundredThousandGrainsTiming) {
    const std::vector<double> radii = trimodal_radii(100000, 3);
    const double R = 0.018;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<double> xyz = place_without_overlap(radii, CylinderRegion{R, 0.0, region_height_for_m(radii, R)}, 4);
    const double trimodal_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<double> mono(100000, 1e-3);
    const auto t1 = std::chrono::steady_clock::now();
    place_without_overlap(mono, CylinderRegion{0.05, 0.0, region_height_for_m(mono, 0.05)}, 4);
    const double mono_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::printf("insertion of 1e5 grains at packing 0.25: 35:5:1 mix %.3f s, mono %.3f s\n", trimodal_s, mono_s);
    EXPECT_EQ(xyz.size(), 300000u);
}
