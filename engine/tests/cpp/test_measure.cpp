// Measurements on known beds: slab profiles of a lattice, free-surface level (flat, tilted, a grain sticking up,
// empty), bulk packing fraction, apparent density, species profiles and the segregation index.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "vtap/measure/measure.hpp"

using namespace vtap::measure;

namespace {

constexpr double kPi = 3.14159265358979323846;
double ball(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Simple cubic lattice of touching spheres (spacing 2r) on the floor z = 0, centres within radius_m - r of the axis.
struct Bed {
    std::vector<double> xyz, radii;
    std::size_t n() const { return radii.size(); }
};
Bed cubic_bed(double r, double radius_m, int layers, double tilt = 0.0) {
    Bed bed;
    const int half = static_cast<int>(radius_m / (2 * r)) + 1;
    for (int k = 0; k < layers; ++k)
        for (int j = -half; j <= half; ++j)
            for (int i = -half; i <= half; ++i) {
                const double x = 2 * r * i, y = 2 * r * j;
                if (std::hypot(x, y) > radius_m - r) continue;
                bed.xyz.insert(bed.xyz.end(), {x, y, r + 2 * r * k + tilt * x});
                bed.radii.push_back(r);
            }
    return bed;
}

}  // namespace

TEST(SlabProfile, LatticeLayersHoldTheirGrains) {
    const double r = 1e-3, R = 20e-3;
    const Bed bed = cubic_bed(r, R, 5);
    const std::size_t per_layer = bed.n() / 5;
    std::vector<double> edges;
    for (int k = 0; k <= 5; ++k) edges.push_back(2 * r * k);
    const std::vector<double> v = slab_solid_volumes_m3(bed.xyz.data(), bed.radii.data(), bed.n(), edges, R, 0, 0);
    ASSERT_EQ(v.size(), 5u);
    for (double vk : v) EXPECT_NEAR(vk / (per_layer * ball(r)), 1.0, 1e-13);
    const std::vector<double> phi = packing_profile(bed.xyz.data(), bed.radii.data(), bed.n(), edges, R, 0, 0);
    for (double p : phi) EXPECT_NEAR(p, per_layer * ball(r) / (kPi * R * R * 2 * r), 1e-13);
    // Slabs through the middle of the layers: each edge cuts every grain of a layer in half, the total is unchanged.
    std::vector<double> shifted = {-1.0, r, 3 * r, 5 * r, 7 * r, 9 * r, 1.0};
    const std::vector<double> vs = slab_solid_volumes_m3(bed.xyz.data(), bed.radii.data(), bed.n(), shifted, R, 0, 0);
    EXPECT_NEAR(vs[0] / (0.5 * per_layer * ball(r)), 1.0, 1e-13);
    EXPECT_NEAR(vs[1] / (per_layer * ball(r)), 1.0, 1e-13);
    EXPECT_NEAR(std::accumulate(vs.begin(), vs.end(), 0.0) / (bed.n() * ball(r)), 1.0, 1e-13);
}

TEST(SlabProfile, OffAxisContainerAndWallCrossingGrain) {
    // A grain cut by the wall of a container whose axis is at (0.3, -0.2): slabs sum to the whole cut volume.
    const double xyz[3] = {0.3 + 0.9, -0.2, 0.1}, radii[1] = {0.25};
    std::vector<double> edges;
    for (int k = 0; k <= 40; ++k) edges.push_back(-0.2 + 0.015 * k);
    const std::vector<double> v = slab_solid_volumes_m3(xyz, radii, 1, edges, 1.0, 0.3, -0.2);
    const double whole = sphere_cylinder_slab_volume(0.9, 0.0, 0.1, 0.25, 1.0, -1, 1);
    EXPECT_GT(whole, 0.1 * ball(0.25));
    EXPECT_LT(whole, 0.9 * ball(0.25));
    EXPECT_NEAR(std::accumulate(v.begin(), v.end(), 0.0), whole, 1e-14 * ball(0.25));
}

TEST(SlabProfile, RejectsBadInputNamingIt) {
    const double xyz[3] = {0, 0, NAN}, radii[1] = {1e-3};
    try {
        slab_solid_volumes_m3(xyz, radii, 1, {0.0, 1.0}, 1.0, 0, 0);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("grain 0"), std::string::npos) << e.what();
    }
    const double ok[3] = {0, 0, 0};
    EXPECT_THROW(slab_solid_volumes_m3(ok, radii, 1, {0.0}, 1.0, 0, 0), std::invalid_argument);
    EXPECT_THROW(slab_solid_volumes_m3(ok, radii, 1, {0.0, 0.0}, 1.0, 0, 0), std::invalid_argument);
    EXPECT_THROW(slab_solid_volumes_m3(ok, radii, 1, {0.0, 1.0}, 0.0, 0, 0), std::invalid_argument);
}

TEST(FreeSurface, FlatLatticeReadsTopPlusRadius) {
    const double r = 1e-3, R = 20e-3;
    const Bed bed = cubic_bed(r, R, 4);
    FreeSurfaceOptions options;
    options.wall_exclusion_m = 2 * r;  // lattice grains stop r short of the wall; the rim columns would read low
    const double level = free_surface_level_m(bed.xyz.data(), bed.radii.data(), bed.n(), R, 0, 0, 0.0, options);
    EXPECT_NEAR(level, 8 * r, 1e-12);
}

TEST(FreeSurface, TiltedSurfaceReadsItsHeightOnTheAxis) {
    const double r = 1e-3, R = 20e-3, slope = 0.2;
    const Bed bed = cubic_bed(r, R, 3, slope);
    FreeSurfaceOptions options;
    options.wall_exclusion_m = 2 * r;
    const double level = free_surface_level_m(bed.xyz.data(), bed.radii.data(), bed.n(), R, 0, 0, 0.0, options);
    const double on_axis = 5 * r + r;  // top-layer centre on the axis + r
    // Bias bound of the design: [0, slope × (column width / 2 + r)] with column width = median diameter = 2r.
    EXPECT_GE(level, on_axis - 1e-12);
    EXPECT_LE(level, on_axis + slope * (r + r));
}

TEST(FreeSurface, OneGrainStickingUpBarelyMovesIt) {
    const double r = 1e-3, R = 20e-3;
    Bed bed = cubic_bed(r, R, 4);
    FreeSurfaceOptions options;
    options.wall_exclusion_m = 2 * r;
    const double flat = free_surface_level_m(bed.xyz.data(), bed.radii.data(), bed.n(), R, 0, 0, 0.0, options);
    bed.xyz.insert(bed.xyz.end(), {0.0, 0.0, 8 * r + 5 * r});
    bed.radii.push_back(r);
    const double bumped = free_surface_level_m(bed.xyz.data(), bed.radii.data(), bed.n(), R, 0, 0, 0.0, options);
    // It overlaps at most the 3 × 3 columns around it (width 2r) out of ≈ π (9 r)² / (2r)² ≈ 254 sampled columns.
    EXPECT_GT(bumped, flat);
    EXPECT_LT(bumped - flat, 6 * r * 9.0 / 200.0);
}

TEST(FreeSurface, EmptyContainerReadsTheFloorAndBadOptionsThrow) {
    EXPECT_EQ(free_surface_level_m(nullptr, nullptr, 0, 0.02, 0, 0, -0.5), -0.5);
    // A grain far outside the container (escaped) reaches no column.
    const double far[3] = {1e300, -1e300, 1.0}, far_r[1] = {1e-3};
    EXPECT_EQ(free_surface_level_m(far, far_r, 1, 0.02, 0, 0, -0.5), -0.5);
    const double xyz[3] = {0, 0, 0}, radii[1] = {1e-3};
    FreeSurfaceOptions bad;
    bad.wall_exclusion_m = 0.02;
    EXPECT_THROW(free_surface_level_m(xyz, radii, 1, 0.02, 0, 0, 0, bad), std::invalid_argument);
    bad.wall_exclusion_m = 0;
    bad.column_width_m = -1;
    EXPECT_THROW(free_surface_level_m(xyz, radii, 1, 0.02, 0, 0, 0, bad), std::invalid_argument);
}

TEST(BulkPackingFraction, SingleGrainAndLattice) {
    // One grain well inside the bulk region: fraction = its volume / region volume, exactly.
    const double xyz[3] = {0.001, 0.0, 0.02}, radii[1] = {0.002};
    const double phi = bulk_packing_fraction(xyz, radii, 1, 0.01, 0, 0, 0.0, 0.04, 0.002, 0.005, 0.01);
    EXPECT_NEAR(phi / (ball(0.002) / (kPi * 0.008 * 0.008 * 0.025)), 1.0, 1e-14);
    // Simple cubic lattice: π/6 in the bulk, up to the region boundary cutting the lattice (≈ r / R').
    const double r = 1e-3, R = 60e-3;
    const Bed bed = cubic_bed(r, R, 10);
    const double level = 20 * r;
    const double bulk = bulk_packing_fraction(bed.xyz.data(), bed.radii.data(), bed.n(), R, 0, 0, 0, level, 5 * r,
                                              4 * r, 4 * r);
    EXPECT_NEAR(bulk, kPi / 6, 0.01);
    EXPECT_THROW(bulk_packing_fraction(xyz, radii, 1, 0.01, 0, 0, 0, 0.04, 0.02, 0, 0), std::invalid_argument);
    EXPECT_THROW(bulk_packing_fraction(xyz, radii, 1, 0.01, 0, 0, 0, 0.04, 0, 0.03, 0.02), std::invalid_argument);
    EXPECT_THROW(bulk_packing_fraction(xyz, radii, 1, 0.01, 0, 0, 0, 0.04, -1e-3, 0, 0), std::invalid_argument);
}

TEST(ApparentDensity, MassOverReadVolume) {
    EXPECT_NEAR(apparent_density_kgpm3(0.1, 0.018, 0.05), 0.1 / (kPi * 0.018 * 0.018 * 0.05), 1e-12);
    EXPECT_THROW(apparent_density_kgpm3(0.1, 0.018, 0.0), std::invalid_argument);
    EXPECT_THROW(apparent_density_kgpm3(-0.1, 0.018, 0.05), std::invalid_argument);
}

TEST(Species, ProfilesMeanHeightsAndSegregationIndex) {
    // Small grains (species 0) in a layer at z = 1 mm, large (species 1) at z = 5 mm.
    std::vector<double> xyz, radii;
    std::vector<std::int32_t> species;
    for (int i = 0; i < 5; ++i) {
        xyz.insert(xyz.end(), {-4e-3 + 2e-3 * i, 0.0, 1e-3});
        radii.push_back(0.5e-3);
        species.push_back(0);
    }
    for (int i = 0; i < 2; ++i) {
        xyz.insert(xyz.end(), {-3e-3 + 6e-3 * i, 0.0, 5e-3});
        radii.push_back(1.5e-3);
        species.push_back(1);
    }
    const std::vector<double> edges = {0.0, 3e-3, 8e-3};
    const std::vector<double> p =
        species_profiles_m3(xyz.data(), radii.data(), species.data(), radii.size(), 2, edges, 0.01, 0, 0);
    ASSERT_EQ(p.size(), 4u);
    EXPECT_NEAR(p[0], 5 * ball(0.5e-3), 1e-20);
    EXPECT_EQ(p[1], 0.0);
    EXPECT_EQ(p[2], 0.0);
    EXPECT_NEAR(p[3], 2 * ball(1.5e-3), 1e-20);
    const std::vector<double> h =
        species_mean_heights_m(xyz.data(), radii.data(), species.data(), radii.size(), 3, 0.0);
    EXPECT_NEAR(h[0], 1e-3, 1e-15);
    EXPECT_NEAR(h[1], 5e-3, 1e-15);
    EXPECT_TRUE(std::isnan(h[2]));
    EXPECT_NEAR(segregation_index(xyz.data(), radii.data(), species.data(), radii.size(), 0, 1, 0.0),
                2.0 * (5e-3 - 1e-3) / (5e-3 + 1e-3), 1e-12);
    // Large at the bottom: negative, same magnitude.
    EXPECT_NEAR(segregation_index(xyz.data(), radii.data(), species.data(), radii.size(), 1, 0, 0.0),
                -2.0 * (5e-3 - 1e-3) / (5e-3 + 1e-3), 1e-12);
    // Same heights: 0.
    for (std::size_t i = 0; i < radii.size(); ++i) xyz[3 * i + 2] = 2e-3;
    EXPECT_NEAR(segregation_index(xyz.data(), radii.data(), species.data(), radii.size(), 0, 1, 0.0), 0.0, 1e-15);
    EXPECT_THROW(segregation_index(xyz.data(), radii.data(), species.data(), radii.size(), 0, 2, 0.0),
                 std::invalid_argument);
    EXPECT_THROW(segregation_index(xyz.data(), radii.data(), species.data(), radii.size(), 1, 1, 0.0),
                 std::invalid_argument);
    species[0] = 7;
    EXPECT_THROW(species_profiles_m3(xyz.data(), radii.data(), species.data(), radii.size(), 2, edges, 0.01, 0, 0),
                 std::invalid_argument);
}
