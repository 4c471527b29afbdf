// Per-species height profiles and a segregation index.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vtap::measure {

// Solid volume (exact) of each species in each slab of the cylinder, row-major [species][slab]
// (num_species rows of z_edges_m.size() - 1 values). species[i] in [0, num_species) for every grain.
std::vector<double> species_profiles_m3(const double* xyz, const double* radii, const std::int32_t* species,
                                        std::size_t n, int num_species, const std::vector<double>& z_edges_m,
                                        double radius_m, double axis_x_m, double axis_y_m);

// Volume-weighted mean centre height above base_z_m of each species (a sphere's centroid is its centre, so this is
// the height of the species' centre of volume, = centre of mass for equal density). NaN for an absent species.
std::vector<double> species_mean_heights_m(const double* xyz, const double* radii, const std::int32_t* species,
                                           std::size_t n, int num_species, double base_z_m);

// Segregation index S = 2 (h_large - h_small) / (h_large + h_small), h the species' volume-weighted mean centre
// height above base_z_m (species_mean_heights_m). S = 0 for a perfect mix, S > 0 when the large grains rise (the
// "Brazil-nut" effect of tapping), S < 0 when the small grains are on top; |S| <= 2.
// Throws std::invalid_argument when a species index is out of range, small == large, or a species is absent.
double segregation_index(const double* xyz, const double* radii, const std::int32_t* species, std::size_t n,
                         int small_species, int large_species, double base_z_m);

}  // namespace vtap::measure
