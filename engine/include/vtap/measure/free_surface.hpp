// The level of the bed's free surface, as a person reads it on a graduated cylinder.
#pragma once

#include <cstddef>

namespace vtap::measure {

struct FreeSurfaceOptions {
    // Width of the square columns the cross-section is divided into; 0 = the median grain diameter (so that every
    // column of a flat top layer touches at least one top grain). At most 2048 columns across (wider if needed).
    double column_width_m = 0.0;
    // Use only columns whose centre lies within radius_m - wall_exclusion_m of the axis (0: the whole section).
    double wall_exclusion_m = 0.0;
};

// Free-surface level (absolute z, same frame as xyz) of the grains in the cylinder of radius radius_m around the
// vertical axis through (axis_x_m, axis_y_m), whose floor is at base_z_m.
//
// Design (what a person reads on a graduated cylinder: where the tops of the grains are): the cross-section is
// divided into a grid of square columns; each column's height is the highest grain top (z_i + r_i) among the grains
// whose horizontal disc overlaps the column (base_z_m for a column no grain reaches: the floor shows); the level is
// the MEAN of the column heights over the columns whose centre is inside the sampled disc.
// - A flat lattice bed reads exactly top-layer centre + r.
// - A tilted planar surface reads its height on the axis (the grid is symmetric about the axis), plus at most
//   slope × (column_width / 2 + r): the highest grain overlapping a column sits on its uphill edge.
// - One grain sticking up by e moves the level by e × (columns it overlaps) / (all columns): robust.
// Cost O(n × columns per grain + columns). Measure grains at rest: flying grains count too.
// Throws std::invalid_argument for radius_m <= 0, column_width_m < 0, wall_exclusion_m outside [0, radius_m),
// or non-finite grains.
double free_surface_level_m(const double* xyz, const double* radii, std::size_t n, double radius_m,
                            double axis_x_m, double axis_y_m, double base_z_m,
                            const FreeSurfaceOptions& options = FreeSurfaceOptions{});

}  // namespace vtap::measure
