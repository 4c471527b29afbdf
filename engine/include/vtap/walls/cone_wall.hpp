// Conical (frustum) wall about a vertical axis: the surface of revolution of the generator segment from
// (radius_bottom, z_bottom) to (radius_top, z_top); open at both ends. radius_bottom < radius_top is a funnel or the
// upper half of an hourglass (orifice at the bottom); radius_bottom > radius_top is the lower half of an hourglass
// (the neck at the top); equal radii give a cylinder section. A radius of 0 closes that end in a point.
// The shell is two-sided (see wall.hpp). Features:
//   0 conical surface  (nearest point on the generator segment)
//   1 bottom rim       circle rho = radius_bottom, z = z_bottom (the orifice of a funnel); absent if radius_bottom = 0
//   2 top rim          circle rho = radius_top, z = z_top;                                   absent if radius_top = 0
// Limitation: the nearest-point model gives one contact per feature; a grain wider than the orifice sitting centred
// in it (a plug) touches the whole rim circle, which this model represents by its nearest point only.
#pragma once

#include "vtap/walls/axisymmetric_profile.hpp"
#include "vtap/walls/wall.hpp"

namespace vtap {

class ConeWall final : public Wall {
public:
    enum Feature : int { surface = 0, bottom_rim = 1, top_rim = 2 };

    // Throws std::invalid_argument unless z_top_m > z_bottom_m, both radii >= 0, not both 0, all finite.
    ConeWall(double z_bottom_m, double radius_bottom_m, double z_top_m, double radius_top_m, double axis_x_m = 0.0,
             double axis_y_m = 0.0);

    int num_features() const override { return 3; }
    int find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const override;

    double z_bottom_m() const { return z_bottom_m_; }
    double radius_bottom_m() const { return radius_bottom_m_; }
    double z_top_m() const { return z_top_m_; }
    double radius_top_m() const { return radius_top_m_; }
    double axis_x_m() const { return axis_x_m_; }
    double axis_y_m() const { return axis_y_m_; }

private:
    double z_bottom_m_, radius_bottom_m_, z_top_m_, radius_top_m_;
    double axis_x_m_, axis_y_m_;
    AxisymmetricProfile profile_;
};

}  // namespace vtap
