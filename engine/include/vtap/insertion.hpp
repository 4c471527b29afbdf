// Random sequential addition (RSA) of spheres without overlap: the initial "poured from above" cloud of a fill.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vtap {

// Vertical cylinder around the z axis (x = y = 0); grains are placed fully inside.
struct CylinderRegion {
    double radius_m = 0.0;
    double z_min_m = 0.0;
    double z_max_m = 0.0;
};

// Axis-aligned box; grains are placed fully inside.
struct BoxRegion {
    std::array<double, 3> lo_m{};
    std::array<double, 3> hi_m{};
};

struct InsertionOptions {
    double min_gap_m = 0.0;            // minimum surface-to-surface distance between grains
    int max_attempts_per_grain = 20000;  // random trials before giving up on one grain
};

// Centres (n × 3, row-major, in the order of radii_m) of non-overlapping spheres placed uniformly at random in the
// region, largest grains first (small grains then fill the gaps between big ones; the reverse order jams early).
// Overlap checks use a hierarchical grid (cells of the smallest diameter + gap, doubling per level; each grain
// stored once, by its centre, in the level whose cell fits its diameter), so a query visits a few cells per level
// whatever the size ratio. Deterministic for a seed.
// Throws std::invalid_argument for a bad region/radius/gap, a grain larger than the region, or a fill whose solid
// volume needs a packing fraction above 0.5 of the region (checked up front), and std::runtime_error when one grain
// cannot be placed after max_attempts_per_grain trials (the message says which, and what packing the fill needs).
std::vector<double> place_without_overlap(const std::vector<double>& radii_m, const CylinderRegion& region,
                                          std::uint64_t seed, const InsertionOptions& options = InsertionOptions{});
std::vector<double> place_without_overlap(const std::vector<double>& radii_m, const BoxRegion& region,
                                          std::uint64_t seed, const InsertionOptions& options = InsertionOptions{});

// Height of a cylinder of radius radius_m that holds these grains at packing_fraction (solid volume / region volume),
// plus one largest diameter so the biggest grains fit fully inside: the column a pour needs. packing_fraction in
// (0, 0.5].
double region_height_for_m(const std::vector<double>& radii_m, double radius_m, double packing_fraction = 0.25);

}  // namespace vtap
