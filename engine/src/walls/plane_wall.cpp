#include "vtap/walls/plane_wall.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vtap {

PlaneWall::PlaneWall(const Vec3& point_m, const Vec3& normal) : point_m_(point_m), normal_(normal) {
    if (!point_m.allFinite()) throw std::invalid_argument("PlaneWall: point_m must be finite");
    const double length = normal.norm();
    if (!(std::isfinite(length) && length > 0.0)) {
        std::ostringstream msg;
        msg << "PlaneWall: normal = (" << normal.x() << ", " << normal.y() << ", " << normal.z()
            << ") must be finite and non-zero";
        throw std::invalid_argument(msg.str());
    }
    normal_ /= length;
}

int PlaneWall::find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const {
    const double distance = (centre_m - point_m_).dot(normal_);  // signed: < 0 behind the plane
    if (!(distance < radius_m) || max_out < 1) return 0;
    out[0].feature = 0;
    out[0].normal = normal_;
    out[0].overlap_m = radius_m - distance;
    out[0].point_m = centre_m - distance * normal_;
    return 1;
}

}  // namespace vtap
