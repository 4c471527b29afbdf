// Private helper of src/measure: visit every (grain, slab) pair with the exact solid volume of that grain in that
// slab of the cylinder. One loop shared by the volume, packing and species profiles.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vtap/measure/sphere_volume.hpp"

namespace vtap::measure::detail {

inline void validate_edges(const std::vector<double>& z_edges_m) {
    if (z_edges_m.size() < 2) {
        std::ostringstream msg;
        msg << "z_edges_m has " << z_edges_m.size() << " entries; allowed: at least 2 (one slab)";
        throw std::invalid_argument(msg.str());
    }
    for (std::size_t k = 0; k < z_edges_m.size(); ++k) {
        if (!std::isfinite(z_edges_m[k])) {
            std::ostringstream msg;
            msg << "z_edges_m[" << k << "] = " << z_edges_m[k] << " is not finite; allowed: finite, strictly increasing";
            throw std::invalid_argument(msg.str());
        }
        if (k > 0 && !(z_edges_m[k] > z_edges_m[k - 1])) {
            std::ostringstream msg;
            msg << "z_edges_m[" << k << "] = " << z_edges_m[k] << " is not above z_edges_m[" << k - 1
                << "] = " << z_edges_m[k - 1] << "; allowed: strictly increasing";
            throw std::invalid_argument(msg.str());
        }
    }
}

inline void validate_cylinder(double radius_m, double axis_x_m, double axis_y_m) {
    if (!std::isfinite(radius_m) || radius_m <= 0.0) {
        std::ostringstream msg;
        msg << "radius_m = " << radius_m << "; allowed: finite and > 0";
        throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(axis_x_m) || !std::isfinite(axis_y_m)) {
        std::ostringstream msg;
        msg << "axis (" << axis_x_m << ", " << axis_y_m << ") is not finite; allowed: finite coordinates in metres";
        throw std::invalid_argument(msg.str());
    }
}

inline void validate_grain(const double* xyz, const double* radii, std::size_t i) {
    const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2], r = radii[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        std::ostringstream msg;
        msg << "grain " << i << ": position (" << x << ", " << y << ", " << z
            << ") is not finite; allowed: finite coordinates in metres";
        throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(r) || r < 0.0) {
        std::ostringstream msg;
        msg << "grain " << i << ": radius " << r << "; allowed: finite and >= 0";
        throw std::invalid_argument(msg.str());
    }
}

// visit(i, k, volume_m3) for each grain i and slab k it reaches inside the cylinder, in increasing (i, k) order
// (a fixed order, so sums are deterministic).
template <class Visit>
void for_each_grain_slab_volume(const double* xyz, const double* radii, std::size_t n,
                                const std::vector<double>& z_edges_m, double radius_m, double axis_x_m,
                                double axis_y_m, Visit&& visit) {
    validate_edges(z_edges_m);
    validate_cylinder(radius_m, axis_x_m, axis_y_m);
    const std::size_t num_slabs = z_edges_m.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
        validate_grain(xyz, radii, i);
        const double dx = xyz[3 * i] - axis_x_m, dy = xyz[3 * i + 1] - axis_y_m, zc = xyz[3 * i + 2];
        const double r = radii[i];
        if (r == 0.0) continue;
        const double d = std::hypot(dx, dy);
        if (d >= radius_m + r) continue;  // outside the cylinder
        const bool inside = d + r <= radius_m;
        // First slab whose top edge is above the bottom pole.
        auto it = std::upper_bound(z_edges_m.begin(), z_edges_m.end(), zc - r);
        std::size_t k = it == z_edges_m.begin() ? 0 : static_cast<std::size_t>(it - z_edges_m.begin()) - 1;
        for (; k < num_slabs && z_edges_m[k] < zc + r; ++k) {
            const double v = inside ? sphere_slab_volume(zc, r, z_edges_m[k], z_edges_m[k + 1])
                                    : sphere_cylinder_slab_volume(dx, dy, zc, r, radius_m, z_edges_m[k],
                                                                  z_edges_m[k + 1]);
            if (v > 0.0) visit(i, k, v);
        }
    }
}

}  // namespace vtap::measure::detail
