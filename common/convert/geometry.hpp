#pragma once
// msg::Pose / Vector3 / Point2 <-> Eigen.

#include <Eigen/Geometry>

#include "argus/msg/geometry.h"
#include "argus/msg/surveillance.h"

namespace argus::convert {

[[nodiscard]] msg::Pose to_msg(const Eigen::Isometry3d& T);
[[nodiscard]] Eigen::Isometry3d from_msg(const msg::Pose& pose);
[[nodiscard]] msg::Vector3 to_msg(const Eigen::Vector3d& v);
[[nodiscard]] Eigen::Vector3d from_msg(const msg::Vector3& v);
/// The 2-D point of surveillance.idl (image [px] or ground [m] quantities; gaze.idl uses it too).
[[nodiscard]] msg::Point2 to_msg(const Eigen::Vector2d& v);
[[nodiscard]] Eigen::Vector2d from_msg(const msg::Point2& p);

}  // namespace argus::convert
