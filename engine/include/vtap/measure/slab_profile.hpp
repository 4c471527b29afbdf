// Solid volume and packing fraction per horizontal slab of a cylindrical container (exact, see sphere_volume.hpp).
#pragma once

#include <cstddef>
#include <vector>

namespace vtap::measure {

// Solid volume of the grains inside the cylinder of radius radius_m (vertical axis through (axis_x_m, axis_y_m)) in
// each slab [z_edges_m[k], z_edges_m[k+1]]. xyz: n rows of (x, y, z) in metres, row-major; radii: n radii.
// Cost O(n × slabs touched per grain): the slab range of each grain is found by binary search.
// Throws std::invalid_argument when z_edges_m has fewer than 2 entries or is not strictly increasing, radius_m <= 0,
// a radius is negative or a coordinate is not finite (the message names the grain index).
std::vector<double> slab_solid_volumes_m3(const double* xyz, const double* radii, std::size_t n,
                                          const std::vector<double>& z_edges_m, double radius_m,
                                          double axis_x_m, double axis_y_m);

// Packing fraction per slab: solid volume / (π radius_m² Δz).
std::vector<double> packing_profile(const double* xyz, const double* radii, std::size_t n,
                                    const std::vector<double>& z_edges_m, double radius_m,
                                    double axis_x_m, double axis_y_m);

}  // namespace vtap::measure
