// Solid volume and packing fraction per slab (exact).
#include "vtap/measure/slab_profile.hpp"

#include "slab_accumulate.hpp"

namespace vtap::measure {

std::vector<double> slab_solid_volumes_m3(const double* xyz, const double* radii, std::size_t n,
                                          const std::vector<double>& z_edges_m, double radius_m,
                                          double axis_x_m, double axis_y_m) {
    std::vector<double> volumes(z_edges_m.size() > 1 ? z_edges_m.size() - 1 : 0, 0.0);
    detail::for_each_grain_slab_volume(xyz, radii, n, z_edges_m, radius_m, axis_x_m, axis_y_m,
                                       [&](std::size_t, std::size_t k, double v) { volumes[k] += v; });
    return volumes;
}

std::vector<double> packing_profile(const double* xyz, const double* radii, std::size_t n,
                                    const std::vector<double>& z_edges_m, double radius_m,
                                    double axis_x_m, double axis_y_m) {
    std::vector<double> fraction = slab_solid_volumes_m3(xyz, radii, n, z_edges_m, radius_m, axis_x_m, axis_y_m);
    const double area = 3.14159265358979323846 * radius_m * radius_m;
    for (std::size_t k = 0; k < fraction.size(); ++k) fraction[k] /= area * (z_edges_m[k + 1] - z_edges_m[k]);
    return fraction;
}

}  // namespace vtap::measure
