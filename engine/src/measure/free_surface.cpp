// Free-surface level as the mean of per-column grain tops (see the header for the design).
#include "vtap/measure/free_surface.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "slab_accumulate.hpp"

namespace vtap::measure {
namespace {

constexpr int kMaxColumnsAcross = 2048;

double median_diameter(const double* radii, std::size_t n) {
    std::vector<double> d(radii, radii + n);
    auto mid = d.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(d.begin(), mid, d.end());
    return 2.0 * *mid;
}

}  // namespace

double free_surface_level_m(const double* xyz, const double* radii, std::size_t n, double radius_m,
                            double axis_x_m, double axis_y_m, double base_z_m, const FreeSurfaceOptions& options) {
    detail::validate_cylinder(radius_m, axis_x_m, axis_y_m);
    if (!std::isfinite(base_z_m)) {
        std::ostringstream msg;
        msg << "base_z_m = " << base_z_m << "; allowed: finite";
        throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(options.column_width_m) || options.column_width_m < 0.0) {
        std::ostringstream msg;
        msg << "column_width_m = " << options.column_width_m << "; allowed: finite and >= 0 (0: median diameter)";
        throw std::invalid_argument(msg.str());
    }
    if (!(options.wall_exclusion_m >= 0.0 && options.wall_exclusion_m < radius_m)) {
        std::ostringstream msg;
        msg << "wall_exclusion_m = " << options.wall_exclusion_m << "; allowed: 0 <= wall_exclusion_m < radius_m = "
            << radius_m;
        throw std::invalid_argument(msg.str());
    }
    for (std::size_t i = 0; i < n; ++i) detail::validate_grain(xyz, radii, i);

    double width = options.column_width_m;
    if (width == 0.0) width = n > 0 ? median_diameter(radii, n) : 2.0 * radius_m;
    width = std::max(width, 2.0 * radius_m / kMaxColumnsAcross);
    // Columns of the given width, centred on the axis so that the grid is symmetric about it.
    const int half = std::max(1, static_cast<int>(std::ceil(radius_m / width - 0.5)));
    const int m = 2 * half + 1;
    auto centre = [&](int index) { return (index - half) * width; };  // column centre relative to the axis
    // Column holding coordinate c (relative to the axis), clamped to [-1, m] before the cast so that a far-away
    // grain cannot overflow the int (its column range then comes out empty).
    auto column_index = [&](double c) {
        const double index = std::floor(c / width + 0.5) + half;
        return static_cast<int>(std::clamp(index, -1.0, static_cast<double>(m)));
    };

    std::vector<double> top(static_cast<std::size_t>(m) * m, base_z_m);
    for (std::size_t i = 0; i < n; ++i) {
        const double px = xyz[3 * i] - axis_x_m, py = xyz[3 * i + 1] - axis_y_m;
        const double r = radii[i], grain_top = xyz[3 * i + 2] + r;
        if (r == 0.0 || grain_top <= base_z_m) continue;
        // Columns whose square [c - w/2, c + w/2] can touch the disc.
        const int ix0 = std::max(0, column_index(px - r)), ix1 = std::min(m - 1, column_index(px + r));
        const int iy0 = std::max(0, column_index(py - r)), iy1 = std::min(m - 1, column_index(py + r));
        for (int iy = iy0; iy <= iy1; ++iy) {
            const double gy = std::max(0.0, std::abs(py - centre(iy)) - 0.5 * width);  // gap to the square
            for (int ix = ix0; ix <= ix1; ++ix) {
                const double gx = std::max(0.0, std::abs(px - centre(ix)) - 0.5 * width);
                if (gx * gx + gy * gy >= r * r) continue;  // the disc does not reach this column
                double& h = top[static_cast<std::size_t>(iy) * m + ix];
                h = std::max(h, grain_top);
            }
        }
    }
    const double sample_radius = radius_m - options.wall_exclusion_m;
    double sum = 0.0;
    long count = 0;
    for (int iy = 0; iy < m; ++iy) {
        for (int ix = 0; ix < m; ++ix) {
            const double x = centre(ix), y = centre(iy);
            if (x * x + y * y > sample_radius * sample_radius) continue;
            sum += top[static_cast<std::size_t>(iy) * m + ix];
            ++count;
        }
    }
    return sum / static_cast<double>(count);  // the axis column is always counted, so count >= 1
}

}  // namespace vtap::measure
