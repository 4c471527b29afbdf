// Prescribed rigid motion of the container along z (tapping): piecewise cubic Hermite through (t, z, vz) knots.
// Inside [t_first, t_last] the position is the Hermite cubic of the surrounding knots (C1: position and velocity
// continuous, velocity equal to the knot values at the knots); before the first / after the last knot the container
// holds that knot's position with zero velocity (a tap sequence starts and ends at rest).
#pragma once

#include <cstddef>
#include <vector>

#include "vtap/vec3.hpp"

namespace vtap {

class ContainerTrajectory {
public:
    // No knots: the container stays at offset 0.
    ContainerTrajectory() = default;
    ContainerTrajectory(std::vector<double> t_s, std::vector<double> z_m, std::vector<double> vz_mps);

    // Throws std::invalid_argument (naming the field, index and value) unless the three vectors have the same,
    // non-zero length, t_s is strictly increasing and every value is finite. On error the old knots are kept.
    void set_knots(std::vector<double> t_s, std::vector<double> z_m, std::vector<double> vz_mps);

    Vec3 offset_m(double t_s) const;          // (0, 0, z(t))
    Vec3 velocity_mps(double t_s) const;      // (0, 0, z'(t))
    Vec3 acceleration_mps2(double t_s) const; // (0, 0, z''(t)); piecewise linear, jumps at knots (for tests)

    const std::vector<double>& knot_times_s() const { return t_s_; }
    const std::vector<double>& knot_positions_m() const { return z_m_; }
    const std::vector<double>& knot_velocities_mps() const { return vz_mps_; }
    std::size_t num_knots() const { return t_s_.size(); }

private:
    struct Local {
        bool inside;       // false: hold (position = held_z_m, velocity = acceleration = 0)
        double held_z_m;
        std::size_t k;     // segment [k, k+1]
        double h, s;       // segment length, normalised time in [0, 1]
    };
    Local locate(double t_s) const;

    std::vector<double> t_s_, z_m_, vz_mps_;
};

}  // namespace vtap
