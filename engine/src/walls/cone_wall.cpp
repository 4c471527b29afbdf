#include "vtap/walls/cone_wall.hpp"

#include <cmath>

#include "wall_validation.hpp"

namespace vtap {
namespace {

AxisymmetricProfile make_profile(double z_bottom_m, double radius_bottom_m, double z_top_m, double radius_top_m,
                                 double axis_x_m, double axis_y_m) {
    using wall_detail::require;
    using wall_detail::require_finite;
    require_finite("ConeWall", "z_bottom_m", z_bottom_m);
    require(std::isfinite(z_top_m) && z_top_m > z_bottom_m, "ConeWall", "z_top_m", z_top_m,
            "z_bottom_m < z_top_m < inf");
    require(std::isfinite(radius_bottom_m) && radius_bottom_m >= 0.0, "ConeWall", "radius_bottom_m", radius_bottom_m,
            "0 <= radius_bottom_m < inf");
    require(std::isfinite(radius_top_m) && radius_top_m >= 0.0, "ConeWall", "radius_top_m", radius_top_m,
            "0 <= radius_top_m < inf");
    require(radius_bottom_m > 0.0 || radius_top_m > 0.0, "ConeWall", "radius_top_m", radius_top_m,
            "> 0 when radius_bottom_m = 0 (both radii zero is a line, not a wall)");
    require_finite("ConeWall", "axis_x_m", axis_x_m);
    require_finite("ConeWall", "axis_y_m", axis_y_m);
    using V = AxisymmetricProfile::Vertex;
    return AxisymmetricProfile(
        axis_x_m, axis_y_m,
        {V{radius_bottom_m, z_bottom_m, radius_bottom_m > 0.0 ? ConeWall::bottom_rim : -1},
         V{radius_top_m, z_top_m, radius_top_m > 0.0 ? ConeWall::top_rim : -1}},
        {ConeWall::surface});
}

}  // namespace

ConeWall::ConeWall(double z_bottom_m, double radius_bottom_m, double z_top_m, double radius_top_m, double axis_x_m,
                   double axis_y_m)
    : z_bottom_m_(z_bottom_m),
      radius_bottom_m_(radius_bottom_m),
      z_top_m_(z_top_m),
      radius_top_m_(radius_top_m),
      axis_x_m_(axis_x_m),
      axis_y_m_(axis_y_m),
      profile_(make_profile(z_bottom_m, radius_bottom_m, z_top_m, radius_top_m, axis_x_m, axis_y_m)) {}

int ConeWall::find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const {
    return profile_.find_contacts(centre_m, radius_m, out, max_out);
}

}  // namespace vtap
