#include "services/uav_navigator/core/egomotion_sensors/strategy.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <string>

#include "common/core/error.hpp"

namespace argus::nav::ego {

std::string_view to_string(Reason r) {
  switch (r) {
    case Reason::kDecided: return "decided";
    case Reason::kFirstFrame: return "first frame";
    case Reason::kBadFrame: return "bad frame";
    case Reason::kBadState: return "bad vehicle state";
    case Reason::kBadCamera: return "bad camera intrinsics";
    case Reason::kBadStamp: return "stamp not increasing";
    case Reason::kTooFewPoints: return "too few tracked points";
    case Reason::kSeparationFailed: return "motion separation failed";
    case Reason::kTooFewStatic: return "too few static points";
    case Reason::kEgomotionFailed: return "egomotion failed";
    case Reason::kProbing: return "probing for depth";
    case Reason::kTranslationUnobservable: return "translation not observable";
    case Reason::kNoDepth: return "no valid depth";
    case Reason::kAllVetoed: return "every direction vetoed";
  }
  return "?";
}

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw usage_error(std::string("egomotion_sensors: ") + what);
}

bool finite(double x) { return std::isfinite(x); }

/// Safe command plus its reason; also forgets the vertical speed (the vehicle hovers).
Command hold(const VehicleView& view, Reason reason, const std::string& why,
             DecisionMemory& memory, Diagnostics& diag) {
  memory.vertical_speed_mps = 0.0;
  diag.reason = reason;
  diag.why = std::string(to_string(reason)) + ": " + why + " -> hover";
  diag.vertical_speed_mps = 0.0;
  return hover_command(view);
}

/// The unit ray of an image point, camera frame.
Eigen::Vector3d camera_ray(const Eigen::Vector2d& p_px, const ForwardCamera& c) {
  return Eigen::Vector3d((p_px.x() - c.cx) / c.fx, (p_px.y() - c.cy) / c.fy, 1.0).normalized();
}

}  // namespace

void validate(const EgomotionSensorsParams& p) {
  require(p.min_tracked_points >= 2, "min_tracked_points must be >= 2");
  require(p.min_static_points >= 8, "min_static_points must be >= 8");
  require(p.min_speed_for_depth_mps > 0.0 && finite(p.min_speed_for_depth_mps),
          "min_speed_for_depth_mps must be finite and > 0");
  for (const double v : p.direction_speed_mps)
    require(v >= 0.0 && finite(v), "direction_speed_mps must be finite and >= 0");
  require(p.max_yaw_offset_rad > 0.0 && finite(p.max_yaw_offset_rad),
          "max_yaw_offset_rad must be finite and > 0");
  require(p.probe_speed_mps >= 0.0 && finite(p.probe_speed_mps),
          "probe_speed_mps must be finite and >= 0");
  require(finite(p.search_yaw_offset_rad), "search_yaw_offset_rad must be finite");
  require(p.min_angle_to_foe_rad >= 0.0 && p.min_angle_to_foe_rad < 1.5707963267948966,
          "min_angle_to_foe_rad must be in [0, pi/2)");
  require(p.baseline_frames >= 1 && p.baseline_frames <= 8, "baseline_frames must be in [1, 8]");
  estimation::validate(p.separation);
  estimation::validate(p.egomotion);
  validate(p.geometry);
  validate(p.clusters, "clusters");
  validate(p.down_clusters, "down_clusters");
  validate(p.encoding.fuzzy, "encoding.fuzzy");
  validate(p.vote);
  validate(p.height);
  // The vision libraries check their params when used: use them once on a small image.
  const cv::Mat probe(32, 32, CV_8UC1, cv::Scalar(0));
  (void)vision::select_points(probe, p.selection);
  (void)vision::track_points(probe, probe, {}, p.tracking);
}

Command hover_command(const VehicleView& view) {
  Command c;
  c.mode = CommandMode::kHold;
  c.yaw_ref_rad = finite(view.yaw_rad) ? view.yaw_rad : 0.0;
  c.forward_speed_mps = 0.0;
  c.hold_altitude = true;
  if (finite(view.position_m.z())) c.altitude_m = view.position_m.z();
  c.vertical_speed_mps = 0.0;
  return c;
}

Command decide(const FlowObservation& flow, const VehicleView& view, const ForwardCamera& camera,
               const Goal& goal, const EgomotionSensorsParams& params, DecisionMemory& memory,
               Diagnostics& diag) {
  // Every tracked point to the sphere once. Flow per second, so that ω is in rad/s and the
  // range over speed in s. image_flow_to_sphere takes one focal length: y is rescaled to fx
  // first. (Pointwise: the static subset below is exactly what converting it alone gives.)
  const double y_scale = camera.fx / camera.fy;
  const std::size_t n = std::min(flow.points_px.size(), flow.flow_px.size());
  std::vector<Eigen::Vector2d> p_all, v_all_s;
  p_all.reserve(n);
  v_all_s.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = flow.points_px[i];
    p_all.emplace_back(p.x(), camera.cy + (p.y() - camera.cy) * y_scale);
    v_all_s.emplace_back(flow.flow_px[i].x() / flow.dt_s, flow.flow_px[i].y() * y_scale / flow.dt_s);
  }
  const estimation::SphericalFlow all = estimation::image_flow_to_sphere(
      p_all, v_all_s, camera.fx, Eigen::Vector2d(camera.cx, camera.cy));

  // seed 000 §4: motion separation on the per-frame flow [px]; with the camera motion known,
  // on its epipolar residuals (vehicle_motion.hpp), converted to px per flow interval.
  const bool epipolar = params.motion_from_vehicle_state && params.epipolar_separation &&
                        flow.vehicle_motion != nullptr;
  estimation::MotionSeparation sep;
  if (epipolar) {
    std::vector<double> d_px2 = epipolar_residuals_rad_s(all.u, all.u_dot, *flow.vehicle_motion,
                                                         params.min_angle_to_foe_rad);
    for (double& d : d_px2) d = std::pow(d * camera.fx * flow.dt_s, 2);  // rad/s -> px² per interval
    sep = estimation::separate_by_residuals(d_px2, params.separation);
  } else {
    sep = estimation::separate_motion(flow.points_px, flow.flow_px, params.separation);
  }
  if (sep.status != estimation::Status::kOk) {
    return hold(view, Reason::kSeparationFailed, std::string(estimation::to_string(sep.status)),
                memory, diag);
  }
  diag.points_px.clear();
  for (std::size_t i = 0; i < sep.labels.size(); ++i) diag.points_px.push_back(flow.points_px[i] + flow.flow_px[i]);
  diag.point_labels = sep.labels;
  diag.static_points = sep.static_count;
  diag.dynamic_points = sep.dynamic_count;
  diag.outlier_points = sep.outlier_count;
  diag.k1_found = sep.k1_found;
  diag.k2_found = sep.k2_found;
  diag.k1_px2 = sep.k1_found ? sep.k1_px2 : 0.0;
  diag.k2_px2 = sep.k2_found ? sep.k2_px2 : 0.0;

  // The static points on the sphere; the dynamic ones as rays for the sensors.
  estimation::SphericalFlow sph;
  std::vector<Eigen::Vector3d> dynamic_rays;
  for (std::size_t i = 0; i < n && i < sep.labels.size(); ++i) {
    if (sep.labels[i] == estimation::PointClass::kStatic) {
      sph.u.push_back(all.u[i]);
      sph.u_dot.push_back(all.u_dot[i]);
    } else if (sep.labels[i] == estimation::PointClass::kDynamic) {
      dynamic_rays.push_back(camera_ray(flow.points_px[i], camera));
    }
  }
  if (sph.u.size() < params.min_static_points) {
    return hold(view, Reason::kTooFewStatic,
                std::to_string(sph.u.size()) + " static points, need " +
                    std::to_string(params.min_static_points),
                memory, diag);
  }

  // seed 000 §5: egomotion and range over speed.
  const estimation::Egomotion ego = estimation::estimate_egomotion(sph.u, sph.u_dot,
                                                                   params.egomotion);
  // Departure (vehicle_motion.hpp): with the vehicle's own motion known, the seed's estimate
  // is only reported, and ω, t and the ranges of eq. (20) come from the vehicle state.
  const bool from_state = params.motion_from_vehicle_state && flow.vehicle_motion != nullptr;
  if (ego.status != estimation::Status::kOk && !from_state) {
    return hold(view, Reason::kEgomotionFailed, std::string(estimation::to_string(ego.status)),
                memory, diag);
  }
  diag.egomotion_valid = ego.status == estimation::Status::kOk;
  diag.seed_omega_rad_s = ego.omega_rad_s;
  diag.seed_t_direction = ego.t_direction;
  diag.egomotion_eigenvalues = ego.eigenvalues;
  diag.motion_from_state = from_state;
  if (from_state) {
    const CameraMotion& m = *flow.vehicle_motion;
    diag.speed_mps = m.velocity_mps.norm();
    diag.omega_rad_s = m.omega_rad_s;
    diag.t_direction = diag.speed_mps > 0.0 ? Eigen::Vector3d(m.velocity_mps / diag.speed_mps)
                                            : Eigen::Vector3d::Zero();
    diag.translation_observable = diag.speed_mps >= params.min_speed_for_depth_mps;
  } else {
    diag.speed_mps = view.velocity_world_mps.norm();
    diag.omega_rad_s = ego.omega_rad_s;
    diag.t_direction = ego.t_direction;
    diag.translation_observable = ego.translation_observable;
  }

  if (!diag.translation_observable || diag.speed_mps < params.min_speed_for_depth_mps) {
    const bool slow = diag.speed_mps < params.min_speed_for_depth_mps;
    if (slow && params.probe_speed_mps > 0.0 && !memory.front_was_near) {
      Command c = hover_command(view);
      c.mode = CommandMode::kFly;
      c.forward_speed_mps = params.probe_speed_mps;
      memory.vertical_speed_mps = 0.0;
      diag.reason = Reason::kProbing;
      std::ostringstream why;
      why << "probing for depth: speed " << diag.speed_mps << " m/s below "
          << params.min_speed_for_depth_mps << " m/s -> straight on at " << params.probe_speed_mps
          << " m/s";
      diag.why = why.str();
      return c;
    }
    return hold(view, Reason::kTranslationUnobservable,
                slow ? "too slow, and the front was near at the last decision"
                     : "translation not separated from rotation (eigenvalue ratio " +
                           std::to_string(ego.eigenvalues.y() / ego.eigenvalues.x()) + ")",
                memory, diag);
  }

  // Rays in the level frame and ranges in metres (NaN = no depth).
  const std::vector<double> state_range_m =
      from_state ? ranges_given_motion_m(sph.u, sph.u_dot, *flow.vehicle_motion,
                                         params.min_angle_to_foe_rad)
                 : std::vector<double>{};
  const Eigen::Matrix3d R = from_state ? flow.vehicle_motion->level_from_camera
                                       : level_from_camera(camera.pitch_down_rad);
  std::vector<AzimuthElevation> ae(sph.u.size());
  std::vector<double> range_m(sph.u.size()), height_m(sph.u.size());
  std::size_t with_depth = 0;
  for (std::size_t i = 0; i < sph.u.size(); ++i) {
    const Eigen::Vector3d r = R * sph.u[i];
    ae[i] = azimuth_elevation(r);
    const double rho = from_state ? state_range_m[i]
                                  : ego.range_over_speed_s[i] * diag.speed_mps;
    const bool ok = (from_state || ego.range_valid[i] != 0) && std::isfinite(rho) && rho > 0.0;
    range_m[i] = ok ? rho : std::numeric_limits<double>::quiet_NaN();
    height_m[i] = ok ? height_above_point_m(r, rho) : std::numeric_limits<double>::quiet_NaN();
    if (ok) ++with_depth;
  }
  diag.depth_points = with_depth;
  if (with_depth == 0) {
    return hold(view, Reason::kNoDepth, "no static point has a finite positive range", memory,
                diag);
  }
  std::vector<AzimuthElevation> dyn_ae;
  for (const auto& r : dynamic_rays) dyn_ae.push_back(azimuth_elevation(R * r));

  // seed 000 §6.2: the five sensors around the heading, and the downward one.
  const Eigen::Vector3d t_level = R * diag.t_direction;
  diag.heading_azimuth_rad = heading_azimuth_rad(t_level, true, params.geometry);
  std::array<DistanceClass, kSensorCount> classes{};
  for (int s = 0; s < kSensorCount; ++s) {
    const auto si = static_cast<std::size_t>(s);
    Sector sector = params.geometry.horizontal[si];
    sector.azimuth_rad += diag.heading_azimuth_rad;
    diag.sensors[si] =
        read_sensor(sector, ae, range_m, dyn_ae, params.clusters, params.encoding);
    classes[si] = diag.sensors[si].distance_class;
  }
  EncodingParams down_encoding;
  down_encoding.fuzzy = params.height.ground;
  down_encoding.empty_class = DistanceClass::kMedium;  // no ground seen: keep the height
  down_encoding.dynamic_points_for_medium = 0;
  down_encoding.dynamic_points_for_near = 0;
  diag.down = read_sensor(params.geometry.down, ae, height_m, {}, params.down_clusters,
                          down_encoding);
  diag.sensors_valid = true;

  // seed 000 §6.3, Table 3: the vote. The goal breaks ties.
  diag.vote = vote(classes, params.vote);
  const double goal_bearing = std::atan2(goal.y_m - view.position_m.y(),
                                         goal.x_m - view.position_m.x());
  const double goal_azimuth = -wrap_angle_rad(goal_bearing - view.yaw_rad);  // positive right
  diag.goal_direction = direction_towards(goal_azimuth, diag.heading_azimuth_rad,
                                          params.geometry);
  const Choice choice = choose_direction(diag.vote, diag.goal_direction);
  diag.vote_why = choice.why;
  memory.front_was_near = classes[static_cast<std::size_t>(SensorId::kFront)] ==
                          DistanceClass::kNear;

  // seed 000 Table 4: height control from the downward sensor and t_y.
  diag.vertical_motion = vertical_motion(-t_level.y(), params.height.zero_band);
  diag.height_action = height_action(diag.vertical_motion, diag.down.distance_class);
  memory.vertical_speed_mps =
      apply_height_action(memory.vertical_speed_mps, diag.height_action, params.height);
  diag.vertical_speed_mps = memory.vertical_speed_mps;

  Command c;
  c.mode = CommandMode::kFly;
  c.hold_altitude = false;
  c.altitude_m = view.position_m.z();
  c.vertical_speed_mps = memory.vertical_speed_mps;
  std::ostringstream why;
  if (!choice.found) {
    // Nowhere to go: stop and turn on the spot towards the goal side to look elsewhere.
    const double turn = goal_azimuth < 0.0 ? params.search_yaw_offset_rad
                                           : -params.search_yaw_offset_rad;
    c.yaw_ref_rad = wrap_angle_rad(view.yaw_rad + turn);
    c.forward_speed_mps = 0.0;
    diag.reason = Reason::kAllVetoed;
    why << "every direction vetoed (" << choice.why << ") -> stop and turn "
        << (turn > 0.0 ? "left" : "right");
  } else {
    diag.direction_chosen = true;
    diag.direction = choice.direction;
    const double az = direction_azimuth_rad(choice.direction, diag.heading_azimuth_rad,
                                            params.geometry);
    // seed 000 §6.3 view control: the camera looks where the vehicle flies.
    c.yaw_ref_rad = yaw_reference_rad(view.yaw_rad, az, params.max_yaw_offset_rad);
    c.forward_speed_mps = params.direction_speed_mps[static_cast<std::size_t>(choice.direction)];
    diag.reason = Reason::kDecided;
    why << "fly " << choice.why;
  }
  why << "; sensors";
  for (int s = 0; s < kSensorCount; ++s) {
    const auto& r = diag.sensors[static_cast<std::size_t>(s)];
    why << ' ' << to_string(static_cast<SensorId>(s)) << '=' << to_string(r.distance_class);
    if (r.has_cluster) why << '(' << r.distance_m << " m)";
  }
  why << "; ground " << to_string(diag.down.distance_class);
  if (diag.down.has_cluster) why << '(' << diag.down.distance_m << " m)";
  why << ", t_y " << to_string(diag.vertical_motion) << " -> " << to_string(diag.height_action);
  diag.why = why.str();
  return c;
}

EgomotionSensors::EgomotionSensors(const EgomotionSensorsParams& params) : params_(params) {
  validate(params_);
}

void EgomotionSensors::reset() {
  history_.clear();
  memory_ = DecisionMemory{};
}

void EgomotionSensors::keep_frame(const cv::Mat& grey, const VehicleView& view) {
  Kept k;
  grey.copyTo(k.grey);
  k.view = view;
  try {
    k.points = vision::select_points(k.grey, params_.selection);
  } catch (const std::exception&) {
    k.points.clear();  // params were validated: only bad data gets here
  }
  history_.push_back(std::move(k));
  while (history_.size() > static_cast<std::size_t>(params_.baseline_frames)) history_.pop_front();
}

StepResult EgomotionSensors::step(const cv::Mat& grey, const VehicleView& view,
                                  const ForwardCamera& camera, const Goal& goal) {
  StepResult out;
  Diagnostics& d = out.diagnostics;
  d.stamp_ns = view.stamp_ns;
  const bool state_ok = view.position_m.allFinite() && view.velocity_world_mps.allFinite() &&
                        finite(view.roll_rad) && finite(view.pitch_rad) && finite(view.yaw_rad) &&
                        finite(goal.x_m) && finite(goal.y_m);
  if (!state_ok) {
    out.command = hold(view, Reason::kBadState, "NaN or inf in the vehicle view or goal",
                       memory_, d);
    return out;
  }
  const bool camera_ok = finite(camera.fx) && finite(camera.fy) && camera.fx > 0.0 &&
                         camera.fy > 0.0 && finite(camera.cx) && finite(camera.cy) &&
                         finite(camera.pitch_down_rad) && camera.width_px > 0 &&
                         camera.height_px > 0;
  if (!camera_ok) {
    out.command = hold(view, Reason::kBadCamera, "intrinsics not finite or focal <= 0",
                       memory_, d);
    return out;
  }
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols != camera.width_px ||
      grey.rows != camera.height_px) {
    out.command = hold(view, Reason::kBadFrame,
                       "need a CV_8UC1 image of " + std::to_string(camera.width_px) + "x" +
                           std::to_string(camera.height_px),
                       memory_, d);
    return out;
  }
  if (history_.empty() || history_.back().grey.size() != grey.size()) {
    history_.clear();
    keep_frame(grey, view);
    d.selected_points = history_.back().points.size();
    out.command = hold(view, Reason::kFirstFrame, "no previous frame to track from", memory_, d);
    return out;
  }
  if (view.stamp_ns <= history_.back().view.stamp_ns) {
    history_.clear();
    keep_frame(grey, view);
    out.command = hold(view, Reason::kBadStamp, "restarting from this frame", memory_, d);
    return out;
  }
  // Track from the oldest kept frame (baseline_frames back once the history is full).
  const Kept& from = history_.front();
  d.dt_s = static_cast<double>(view.stamp_ns - from.view.stamp_ns) * 1e-9;
  d.selected_points = from.points.size();
  const CameraMotion motion = camera_motion(from.view, view, camera);

  // seed 000 §3: LK with the forward-backward check.
  std::vector<Eigen::Vector2d> p, v;
  try {
    const std::vector<vision::TrackedPoint> tracked =
        vision::track_points(from.grey, grey, from.points, params_.tracking);
    for (const auto& t : tracked) {
      if (t.status != vision::TrackStatus::kOk) continue;
      p.emplace_back(t.p.x, t.p.y);
      v.emplace_back(t.q.x - t.p.x, t.q.y - t.p.y);
    }
  } catch (const std::exception&) {
    p.clear();
    v.clear();
  }
  keep_frame(grey, view);  // may drop `from`: nothing below uses it
  d.tracked_points = p.size();
  if (p.size() < params_.min_tracked_points) {
    out.command = hold(view, Reason::kTooFewPoints,
                       std::to_string(p.size()) + " points tracked, need " +
                           std::to_string(params_.min_tracked_points),
                       memory_, d);
    return out;
  }
  const FlowObservation flow{p, v, d.dt_s, &motion};
  out.command = decide(flow, view, camera, goal, params_, memory_, d);
  return out;
}

}  // namespace argus::nav::ego
