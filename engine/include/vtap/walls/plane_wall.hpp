// Infinite plane bounding a half-space: the side the normal points into is free, the other side is solid (a grain
// whose centre is behind the plane is still pushed back out along the normal). Feature 0: the plane.
#pragma once

#include "vtap/walls/wall.hpp"

namespace vtap {

class PlaneWall final : public Wall {
public:
    // normal need not be unit length; throws std::invalid_argument for a zero/non-finite normal or point.
    PlaneWall(const Vec3& point_m, const Vec3& normal);

    int num_features() const override { return 1; }
    int find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const override;

    const Vec3& point_m() const { return point_m_; }
    const Vec3& normal() const { return normal_; }  // unit

private:
    Vec3 point_m_;
    Vec3 normal_;
};

}  // namespace vtap
