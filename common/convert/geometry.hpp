#pragma once
// msg::Pose / Vector3 / Quaternion <-> Eigen.

#include <Eigen/Geometry>

#include "argus/msg/geometry.h"

namespace argus::convert {

[[nodiscard]] msg::Pose to_msg(const Eigen::Isometry3d& T);
[[nodiscard]] Eigen::Isometry3d from_msg(const msg::Pose& pose);

}  // namespace argus::convert
