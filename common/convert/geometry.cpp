#include "common/convert/geometry.hpp"

namespace argus::convert {

msg::Pose to_msg(const Eigen::Isometry3d& T) {
  msg::Pose p;
  const Eigen::Vector3d t = T.translation();
  p.position_m().x(t.x());
  p.position_m().y(t.y());
  p.position_m().z(t.z());
  const Eigen::Quaterniond q(T.rotation());
  p.orientation().w(q.w());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  return p;
}

Eigen::Isometry3d from_msg(const msg::Pose& pose) {
  const auto& o = pose.orientation();
  Eigen::Quaterniond q(o.w(), o.x(), o.y(), o.z());
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position_m().x(), pose.position_m().y(),
                                    pose.position_m().z());
  return T;
}

msg::Vector3 to_msg(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

Eigen::Vector3d from_msg(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

msg::Point2 to_msg(const Eigen::Vector2d& v) {
  msg::Point2 p;
  p.x(v.x());
  p.y(v.y());
  return p;
}

Eigen::Vector2d from_msg(const msg::Point2& p) { return {p.x(), p.y()}; }

}  // namespace argus::convert
