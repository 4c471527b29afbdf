// Shared geometry of the walls of revolution about a vertical axis (cylinder, cone): the wall is a polyline in the
// meridian half-plane (rho >= 0, z); the nearest point of the surface to a sphere centre lies in the centre's
// meridian plane, so the 3-D contact reduces to a 2-D point-to-segment distance.
// Segments are faces; the polyline's vertices (away from the axis) are rim circles (edges). A sphere near a vertex
// whose nearest point on both adjacent segments is that vertex gets one edge contact, not two; a sphere in an
// inside corner gets one contact per face (their nearest points differ), so nothing is counted twice and no gap is
// left between face and edge regions.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "vtap/walls/wall.hpp"

namespace vtap {

class AxisymmetricProfile {
public:
    struct Vertex {
        double rho_m, z_m;
        int edge_feature;  // feature id of the rim circle at this vertex; -1: no edge here (on the axis)
    };
    static constexpr std::size_t kMaxVertices = 8;  // lets find_contacts work without allocating
    // Segment k joins vertices k and k+1 and has face feature id face_features[k].
    AxisymmetricProfile(double axis_x_m, double axis_y_m, std::vector<Vertex> vertices, std::vector<int> face_features);

    int find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const;
    int max_contacts() const { return static_cast<int>(vertices_.size() + face_features_.size()); }

private:
    double axis_x_m_, axis_y_m_;
    std::vector<Vertex> vertices_;
    std::vector<int> face_features_;
};

}  // namespace vtap
