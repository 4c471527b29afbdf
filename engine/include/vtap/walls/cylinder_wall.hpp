// Vertical cylindrical container wall (the measuring cylinder): open top, optionally closed bottom, axis parallel to
// z through (axis_x_m, axis_y_m) of the container frame. Grains live inside; the shell is two-sided (see wall.hpp).
// Features:
//   0 lateral surface  rho = R, z in [z_bottom, z_bottom + height]
//   1 bottom disc      z = z_bottom, rho <= R                      (only if closed_bottom)
//   2 top rim          circle rho = R, z = z_bottom + height      (edge contact from any side)
//   3 bottom rim       circle rho = R, z = z_bottom               (edge seen from outside/below; the open rim if
//                                                                  !closed_bottom)
// A grain inside the bottom corner touches features 0 and 1 (exactly these two); see axisymmetric_profile.hpp.
#pragma once

#include "vtap/walls/axisymmetric_profile.hpp"
#include "vtap/walls/wall.hpp"

namespace vtap {

class CylinderWall final : public Wall {
public:
    enum Feature : int { lateral = 0, bottom_disc = 1, top_rim = 2, bottom_rim = 3 };

    // Throws std::invalid_argument unless radius_m > 0, height_m > 0 and all values finite.
    CylinderWall(double radius_m, double z_bottom_m, double height_m, bool closed_bottom, double axis_x_m = 0.0,
                 double axis_y_m = 0.0);

    int num_features() const override { return 4; }
    int find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const override;

    double radius_m() const { return radius_m_; }
    double z_bottom_m() const { return z_bottom_m_; }
    double height_m() const { return height_m_; }
    bool closed_bottom() const { return closed_bottom_; }
    double axis_x_m() const { return axis_x_m_; }
    double axis_y_m() const { return axis_y_m_; }

private:
    double radius_m_, z_bottom_m_, height_m_;
    bool closed_bottom_;
    double axis_x_m_, axis_y_m_;
    AxisymmetricProfile profile_;
};

}  // namespace vtap
