#include "vtap/container_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace vtap {
namespace {

void check_finite(const std::vector<double>& values, const char* field) {
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i])) {
            std::ostringstream msg;
            msg << "ContainerTrajectory: " << field << "[" << i << "] = " << values[i] << " must be finite";
            throw std::invalid_argument(msg.str());
        }
    }
}

}  // namespace

ContainerTrajectory::ContainerTrajectory(std::vector<double> t_s, std::vector<double> z_m, std::vector<double> vz_mps) {
    set_knots(std::move(t_s), std::move(z_m), std::move(vz_mps));
}

void ContainerTrajectory::set_knots(std::vector<double> t_s, std::vector<double> z_m, std::vector<double> vz_mps) {
    if (t_s.size() != z_m.size() || t_s.size() != vz_mps.size()) {
        std::ostringstream msg;
        msg << "ContainerTrajectory: t_s has " << t_s.size() << " values, z_m " << z_m.size() << ", vz_mps "
            << vz_mps.size() << "; all three must have the same length";
        throw std::invalid_argument(msg.str());
    }
    if (t_s.empty()) throw std::invalid_argument("ContainerTrajectory: need at least 1 knot (t_s is empty)");
    check_finite(t_s, "t_s");
    check_finite(z_m, "z_m");
    check_finite(vz_mps, "vz_mps");
    for (std::size_t i = 1; i < t_s.size(); ++i) {
        if (!(t_s[i] > t_s[i - 1])) {
            std::ostringstream msg;
            msg.precision(17);
            msg << "ContainerTrajectory: t_s[" << i << "] = " << t_s[i] << " is not greater than t_s[" << i - 1
                << "] = " << t_s[i - 1] << "; knot times must be strictly increasing";
            throw std::invalid_argument(msg.str());
        }
    }
    t_s_ = std::move(t_s);
    z_m_ = std::move(z_m);
    vz_mps_ = std::move(vz_mps);
}

ContainerTrajectory::Local ContainerTrajectory::locate(double t) const {
    Local local{false, 0.0, 0, 0.0, 0.0};
    const std::size_t n = t_s_.size();
    if (n == 0) return local;
    if (n == 1 || t < t_s_.front() || t > t_s_.back()) {
        local.held_z_m = (n == 1 || t < t_s_.front()) ? z_m_.front() : z_m_.back();
        return local;
    }
    // segment k with t_s_[k] <= t <= t_s_[k+1]
    std::size_t k = static_cast<std::size_t>(std::upper_bound(t_s_.begin(), t_s_.end(), t) - t_s_.begin());
    k = k == 0 ? 0 : k - 1;
    if (k > n - 2) k = n - 2;
    local.inside = true;
    local.k = k;
    local.h = t_s_[k + 1] - t_s_[k];
    local.s = (t - t_s_[k]) / local.h;
    return local;
}

Vec3 ContainerTrajectory::offset_m(double t) const {
    const Local l = locate(t);
    if (!l.inside) return Vec3(0.0, 0.0, l.held_z_m);
    const double s = l.s, s2 = s * s, s3 = s2 * s;
    const double z = (2.0 * s3 - 3.0 * s2 + 1.0) * z_m_[l.k] + (s3 - 2.0 * s2 + s) * l.h * vz_mps_[l.k] +
                     (-2.0 * s3 + 3.0 * s2) * z_m_[l.k + 1] + (s3 - s2) * l.h * vz_mps_[l.k + 1];
    return Vec3(0.0, 0.0, z);
}

Vec3 ContainerTrajectory::velocity_mps(double t) const {
    const Local l = locate(t);
    if (!l.inside) return Vec3::Zero();
    const double s = l.s, s2 = s * s;
    const double dz = ((6.0 * s2 - 6.0 * s) * (z_m_[l.k] - z_m_[l.k + 1])) / l.h +
                      (3.0 * s2 - 4.0 * s + 1.0) * vz_mps_[l.k] + (3.0 * s2 - 2.0 * s) * vz_mps_[l.k + 1];
    return Vec3(0.0, 0.0, dz);
}

Vec3 ContainerTrajectory::acceleration_mps2(double t) const {
    const Local l = locate(t);
    if (!l.inside) return Vec3::Zero();
    const double s = l.s;
    const double ddz = ((12.0 * s - 6.0) * (z_m_[l.k] - z_m_[l.k + 1])) / (l.h * l.h) +
                       ((6.0 * s - 4.0) * vz_mps_[l.k] + (6.0 * s - 2.0) * vz_mps_[l.k + 1]) / l.h;
    return Vec3(0.0, 0.0, ddz);
}

}  // namespace vtap
