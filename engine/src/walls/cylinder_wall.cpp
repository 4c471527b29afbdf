#include "vtap/walls/cylinder_wall.hpp"

#include <cmath>

#include "wall_validation.hpp"

namespace vtap {
namespace {

AxisymmetricProfile make_profile(double radius_m, double z_bottom_m, double height_m, bool closed_bottom,
                                 double axis_x_m, double axis_y_m) {
    using wall_detail::require;
    using wall_detail::require_finite;
    require(std::isfinite(radius_m) && radius_m > 0.0, "CylinderWall", "radius_m", radius_m, "0 < radius_m < inf");
    require_finite("CylinderWall", "z_bottom_m", z_bottom_m);
    require(std::isfinite(height_m) && height_m > 0.0, "CylinderWall", "height_m", height_m, "0 < height_m < inf");
    require_finite("CylinderWall", "axis_x_m", axis_x_m);
    require_finite("CylinderWall", "axis_y_m", axis_y_m);
    const double z_top_m = z_bottom_m + height_m;
    using V = AxisymmetricProfile::Vertex;
    if (closed_bottom) {
        return AxisymmetricProfile(
            axis_x_m, axis_y_m,
            {V{0.0, z_bottom_m, -1}, V{radius_m, z_bottom_m, CylinderWall::bottom_rim},
             V{radius_m, z_top_m, CylinderWall::top_rim}},
            {CylinderWall::bottom_disc, CylinderWall::lateral});
    }
    return AxisymmetricProfile(axis_x_m, axis_y_m,
                               {V{radius_m, z_bottom_m, CylinderWall::bottom_rim},
                                V{radius_m, z_top_m, CylinderWall::top_rim}},
                               {CylinderWall::lateral});
}

}  // namespace

CylinderWall::CylinderWall(double radius_m, double z_bottom_m, double height_m, bool closed_bottom, double axis_x_m,
                           double axis_y_m)
    : radius_m_(radius_m),
      z_bottom_m_(z_bottom_m),
      height_m_(height_m),
      closed_bottom_(closed_bottom),
      axis_x_m_(axis_x_m),
      axis_y_m_(axis_y_m),
      profile_(make_profile(radius_m, z_bottom_m, height_m, closed_bottom, axis_x_m, axis_y_m)) {}

int CylinderWall::find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const {
    return profile_.find_contacts(centre_m, radius_m, out, max_out);
}

}  // namespace vtap
