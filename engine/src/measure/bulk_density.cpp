// Bulk packing fraction in the region away from wall, floor and surface; apparent density.
#include "vtap/measure/bulk_density.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "vtap/measure/slab_profile.hpp"

namespace vtap::measure {
namespace {

void require_gap(const char* name, double value) {
    if (!std::isfinite(value) || value < 0.0) {
        std::ostringstream msg;
        msg << name << " = " << value << "; allowed: finite and >= 0 (metres)";
        throw std::invalid_argument(msg.str());
    }
}

}  // namespace

double bulk_packing_fraction(const double* xyz, const double* radii, std::size_t n, double radius_m,
                             double axis_x_m, double axis_y_m, double base_z_m, double free_surface_z_m,
                             double wall_gap_m, double bottom_gap_m, double top_gap_m) {
    require_gap("wall_gap_m", wall_gap_m);
    require_gap("bottom_gap_m", bottom_gap_m);
    require_gap("top_gap_m", top_gap_m);
    if (!std::isfinite(base_z_m) || !std::isfinite(free_surface_z_m)) {
        std::ostringstream msg;
        msg << "base_z_m = " << base_z_m << ", free_surface_z_m = " << free_surface_z_m << "; allowed: finite";
        throw std::invalid_argument(msg.str());
    }
    if (!(wall_gap_m < radius_m)) {
        std::ostringstream msg;
        msg << "wall_gap_m = " << wall_gap_m << "; allowed: 0 <= wall_gap_m < radius_m = " << radius_m;
        throw std::invalid_argument(msg.str());
    }
    const double z0 = base_z_m + bottom_gap_m, z1 = free_surface_z_m - top_gap_m;
    if (!(z1 > z0)) {
        std::ostringstream msg;
        msg << "bulk region is empty: free_surface_z_m - top_gap_m = " << z1 << " <= base_z_m + bottom_gap_m = " << z0
            << "; allowed: gaps that leave a region of positive height";
        throw std::invalid_argument(msg.str());
    }
    const double bulk_radius = radius_m - wall_gap_m;
    const std::vector<double> solid = slab_solid_volumes_m3(xyz, radii, n, {z0, z1}, bulk_radius, axis_x_m, axis_y_m);
    return solid[0] / (3.14159265358979323846 * bulk_radius * bulk_radius * (z1 - z0));
}

double apparent_density_kgpm3(double mass_kg, double radius_m, double fill_height_m) {
    if (!std::isfinite(mass_kg) || mass_kg < 0.0) {
        std::ostringstream msg;
        msg << "mass_kg = " << mass_kg << "; allowed: finite and >= 0";
        throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(radius_m) || radius_m <= 0.0) {
        std::ostringstream msg;
        msg << "radius_m = " << radius_m << "; allowed: finite and > 0";
        throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(fill_height_m) || fill_height_m <= 0.0) {
        std::ostringstream msg;
        msg << "fill_height_m = " << fill_height_m << "; allowed: finite and > 0 (free-surface level above the floor)";
        throw std::invalid_argument(msg.str());
    }
    return mass_kg / (3.14159265358979323846 * radius_m * radius_m * fill_height_m);
}

}  // namespace vtap::measure
