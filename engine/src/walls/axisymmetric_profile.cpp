#include "vtap/walls/axisymmetric_profile.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace vtap {

AxisymmetricProfile::AxisymmetricProfile(double axis_x_m, double axis_y_m, std::vector<Vertex> vertices,
                                         std::vector<int> face_features)
    : axis_x_m_(axis_x_m), axis_y_m_(axis_y_m), vertices_(std::move(vertices)), face_features_(std::move(face_features)) {
    if (vertices_.size() < 2 || vertices_.size() > kMaxVertices || face_features_.size() + 1 != vertices_.size())
        throw std::invalid_argument("AxisymmetricProfile: need 2 <= n <= 8 vertices and n - 1 face features");
}

namespace {

struct Foot {
    double t;          // parameter of the nearest point on the segment, clamped to [0, 1]
    double rho, z;     // nearest point
};

Foot nearest_on_segment(double q_rho, double q_z, double a_rho, double a_z, double b_rho, double b_z) {
    const double d_rho = b_rho - a_rho, d_z = b_z - a_z;
    const double len_sq = d_rho * d_rho + d_z * d_z;
    double t = ((q_rho - a_rho) * d_rho + (q_z - a_z) * d_z) / len_sq;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return {t, a_rho + t * d_rho, a_z + t * d_z};
}

}  // namespace

int AxisymmetricProfile::find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const {
    // Meridian half-plane of the centre: radial unit u, coordinates (rho, z).
    const double dx = centre_m.x() - axis_x_m_, dy = centre_m.y() - axis_y_m_;
    const double rho = std::sqrt(dx * dx + dy * dy);
    // On the axis every meridian is equivalent; any fixed choice keeps the result deterministic.
    const double ux = rho > 0.0 ? dx / rho : 1.0, uy = rho > 0.0 ? dy / rho : 0.0;
    const double z = centre_m.z();
    int count = 0;

    auto emit = [&](int feature, double foot_rho, double foot_z, double n_rho, double n_z, double dist) {
        if (count >= max_out || !(dist < radius_m)) return;
        WallContact& c = out[count++];
        c.feature = feature;
        c.normal = Vec3(n_rho * ux, n_rho * uy, n_z);
        c.overlap_m = radius_m - dist;
        c.point_m = Vec3(axis_x_m_ + foot_rho * ux, axis_y_m_ + foot_rho * uy, foot_z);
    };

    const std::size_t n_seg = face_features_.size();
    // clamped_at[k]: how many adjacent segments have their nearest point at vertex k (an end vertex has one).
    std::array<int, kMaxVertices> clamped{};

    for (std::size_t k = 0; k < n_seg; ++k) {
        const Vertex& a = vertices_[k];
        const Vertex& b = vertices_[k + 1];
        const Foot foot = nearest_on_segment(rho, z, a.rho_m, a.z_m, b.rho_m, b.z_m);
        // A foot at an end that has no rim (the axis) still belongs to the face.
        const bool at_a = foot.t <= 0.0 && a.edge_feature >= 0;
        const bool at_b = foot.t >= 1.0 && b.edge_feature >= 0;
        const double d_rho = b.rho_m - a.rho_m, d_z = b.z_m - a.z_m;
        const double len = std::sqrt(d_rho * d_rho + d_z * d_z);
        const double face_n_rho = -d_z / len, face_n_z = d_rho / len;  // towards the inside of the polyline
        if (at_a) {
            ++clamped[k];
        } else if (at_b) {
            ++clamped[k + 1];
        } else if (foot.t > 0.0 && foot.t < 1.0) {
            // Interior foot: the normal is the segment's own, signed by the side the centre is on (exact, and well
            // defined for a centre on the shell: then it points to the inside).
            double n_rho = face_n_rho, n_z = face_n_z;
            double signed_dist = (rho - a.rho_m) * n_rho + (z - a.z_m) * n_z;
            if (signed_dist < 0.0) {
                n_rho = -n_rho;
                n_z = -n_z;
                signed_dist = -signed_dist;
            }
            emit(face_features_[k], rho - signed_dist * n_rho, z - signed_dist * n_z, n_rho, n_z, signed_dist);
        } else {
            // Foot at an end on the axis (a disc centre, a cone tip): the face's nearest point is that end.
            const double n_rho0 = rho - foot.rho, n_z0 = z - foot.z;
            const double dist = std::sqrt(n_rho0 * n_rho0 + n_z0 * n_z0);
            if (dist > 0.0) {
                emit(face_features_[k], foot.rho, foot.z, n_rho0 / dist, n_z0 / dist, dist);
            } else {
                emit(face_features_[k], foot.rho, foot.z, face_n_rho, face_n_z, 0.0);
            }
        }
    }
    // A rim is touched only where it is the nearest point of every adjacent face (the convex side of the corner);
    // where one face has an interior foot, that face is nearer and already carries the contact.
    for (std::size_t k = 0; k < vertices_.size(); ++k) {
        const Vertex& v = vertices_[k];
        if (v.edge_feature < 0) continue;
        const int adjacent = (k > 0 ? 1 : 0) + (k + 1 < vertices_.size() ? 1 : 0);
        if (clamped[k] != adjacent) continue;
        const double n_rho0 = rho - v.rho_m, n_z0 = z - v.z_m;
        const double dist = std::sqrt(n_rho0 * n_rho0 + n_z0 * n_z0);
        if (!(dist < radius_m)) continue;
        if (dist > 0.0) {
            emit(v.edge_feature, v.rho_m, v.z_m, n_rho0 / dist, n_z0 / dist, dist);
        } else {
            // centre exactly on the rim: along the adjacent segment, away from it
            const Vertex& other = k > 0 ? vertices_[k - 1] : vertices_[k + 1];
            const double o_rho = v.rho_m - other.rho_m, o_z = v.z_m - other.z_m;
            const double len = std::sqrt(o_rho * o_rho + o_z * o_z);
            emit(v.edge_feature, v.rho_m, v.z_m, o_rho / len, o_z / len, 0.0);
        }
    }
    return count;
}

}  // namespace vtap
