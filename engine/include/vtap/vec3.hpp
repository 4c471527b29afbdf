// Small fixed-size vector type shared by the whole engine.
#pragma once

#include <Eigen/Core>

namespace vtap {

using Vec3 = Eigen::Vector3d;

}  // namespace vtap
