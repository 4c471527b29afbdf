// Bulk packing fraction away from the walls, and the apparent (instrument) density a tester reports.
#pragma once

#include <cstddef>

namespace vtap::measure {

// Solid fraction (exact) inside the region {r_axis <= radius_m - wall_gap_m,
// base_z_m + bottom_gap_m <= z <= free_surface_z_m - top_gap_m}: the bulk, away from the ordering influence of the
// wall, the floor and the loose surface layer. Gaps are in metres (typically 2-5 grain diameters).
// Throws std::invalid_argument (naming the field and value) when a gap is negative, wall_gap_m >= radius_m, or the
// region is empty (free_surface_z_m - top_gap_m <= base_z_m + bottom_gap_m).
double bulk_packing_fraction(const double* xyz, const double* radii, std::size_t n, double radius_m,
                             double axis_x_m, double axis_y_m, double base_z_m, double free_surface_z_m,
                             double wall_gap_m, double bottom_gap_m, double top_gap_m);

// Apparent density read on the instrument: mass_kg / (π radius_m² fill_height_m), fill_height_m the free-surface
// level above the container floor. Throws for mass_kg < 0, radius_m <= 0 or fill_height_m <= 0.
double apparent_density_kgpm3(double mass_kg, double radius_m, double fill_height_m);

}  // namespace vtap::measure
