#include "services/binocular_tracker/offline/gaze_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>

#include <opencv2/core.hpp>

#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "common/world/renderer.hpp"
#include "common/world/world.hpp"

namespace argus::gaze {

namespace {

struct Fnv {
  uint64_t h = 1469598103934665603ULL;
  template <typename T>
  void add(const T& v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  }
};

/// Projection [px from the principal point] of a world point; false behind the camera.
bool project(const Eigen::Isometry3d& T_world_camera, double f_px, const Eigen::Vector3d& p_world,
             Eigen::Vector2d* px) {
  const Eigen::Vector3d p = T_world_camera.inverse() * p_world;
  if (!(p.z() > 0.05)) return false;
  *px = {f_px * p.x() / p.z(), f_px * p.y() / p.z()};
  return true;
}

}  // namespace

kinematics::PanTiltHeadGeometry GazeLoopParams::default_head_geometry() {
  kinematics::PanTiltHeadGeometry g;
  g.T_world_base = Eigen::Isometry3d::Identity();
  g.T_world_base.translate(Eigen::Vector3d(0.0, -12.0, 1.5));
  g.T_world_base.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  g.baseline_m = 0.2794;  // TRICLOPS, 11 in
  g.tilt_height_m = 0.1;  // as vehicle_dynamics.proto Head defaults
  g.eye_forward_m = 0.05;
  return g;
}

GazeTrackerSetup GazeLoopParams::default_tracker_setup() {
  GazeTrackerSetup s;
  // Lens calibration over 1-10 m (0.1-1 dpt), cubic: the table the config would carry.
  const PolynomialFit fit = ideal_lens_depth_model(3, 0.1, 1.0);
  s.focus_depth_model = fit.polynomial;
  s.gaze.auto_focus.focus_min = 0.1;
  s.gaze.auto_focus.focus_max = 1.0;
  return s;
}

config::WorldConfig plaza_world(const std::vector<Eigen::Vector2d>& waypoints, double speed_mps) {
  config::WorldConfig w;
  w.set_scene(config::WorldConfig::PLAZA);
  w.set_seed(1);
  auto* plaza = w.mutable_plaza();
  plaza->set_random_people(0);
  auto* person = plaza->add_person();
  person->set_id(100);
  person->set_speed_mps(speed_mps);
  person->set_loop(false);
  for (const Eigen::Vector2d& p : waypoints) {
    auto* wp = person->add_waypoint();
    wp->set_x_m(p.x());
    wp->set_y_m(p.y());
  }
  w.set_target_id(100);
  return w;
}

std::vector<Eigen::Vector2d> rounded_path(const std::vector<Eigen::Vector2d>& corners,
                                          double radius_m) {
  if (corners.size() < 3) return corners;
  std::vector<Eigen::Vector2d> out{corners.front()};
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    const Eigen::Vector2d a = (corners[i - 1] - corners[i]).normalized();
    const Eigen::Vector2d b = (corners[i + 1] - corners[i]).normalized();
    const double half = 0.5 * std::acos(std::clamp(a.dot(b), -1.0, 1.0));  // half the inner angle
    if (!(half > 1e-3) || !(half < std::numbers::pi / 2 - 1e-3)) {
      out.push_back(corners[i]);
      continue;
    }
    // Tangent points at distance r / tan(half) from the corner, the centre on the bisector.
    const double d = radius_m / std::tan(half);
    const Eigen::Vector2d t0 = corners[i] + d * a, t1 = corners[i] + d * b;
    const Eigen::Vector2d centre = corners[i] + (radius_m / std::sin(half)) * (a + b).normalized();
    const double a0 = std::atan2(t0.y() - centre.y(), t0.x() - centre.x());
    double sweep = std::atan2(t1.y() - centre.y(), t1.x() - centre.x()) - a0;
    while (sweep > std::numbers::pi) sweep -= 2 * std::numbers::pi;
    while (sweep < -std::numbers::pi) sweep += 2 * std::numbers::pi;
    const int n = std::max(2, static_cast<int>(std::ceil(std::fabs(sweep) * radius_m / 0.1)));
    for (int k = 0; k <= n; ++k) {
      const double ang = a0 + sweep * k / n;
      out.push_back(centre + radius_m * Eigen::Vector2d(std::cos(ang), std::sin(ang)));
    }
  }
  out.push_back(corners.back());
  return out;
}

world::Box pillar(double x_m, double y_m, double side_m, double height_m) {
  world::Box b;
  b.min_m = {x_m - side_m / 2, y_m - side_m / 2, 0.0};
  b.max_m = {x_m + side_m / 2, y_m + side_m / 2, height_m};
  b.material = world::Material::kConcrete;
  b.top_material = world::Material::kConcrete;
  b.kind = world::Kind::kObstacle;
  b.id = 9000;
  return b;
}

GazeLoopResult run_gaze_closed_loop(const GazeLoopParams& params, const GazeLoopObserver& observer) {
  if (!(params.physics_rate_hz > 0.0) || !(params.frame_rate_hz > 0.0) ||
      !(params.duration_s > 0.0)) {
    throw usage_error("GazeLoopParams: rates and duration must be > 0");
  }
  const int64_t frame_ns = time::s_to_ns(1.0 / params.frame_rate_hz);
  const int64_t physics_ns = time::s_to_ns(1.0 / params.physics_rate_hz);
  if (physics_ns <= 0 || frame_ns % physics_ns != 0) {
    throw usage_error("GazeLoopParams: the frame period must be a whole number of physics steps");
  }
  // The world, with the extra boxes.
  world::Scene scene = world::build_scene(params.world);
  for (const world::Box& b : params.extra_boxes) scene.boxes.push_back(b);
  const world::World w(std::move(scene));
  world::Renderer renderer(w, world::render_params(params.world));
  camera::EyeRenderer eyes(params.eyes);

  GazeTrackerSetup setup = params.tracker;
  setup.geometry = params.geometry;
  setup.head = params.head;
  setup.tracker.frame_period_ns = frame_ns;
  GazeTracker tracker(setup);

  dynamics::HeadState initial;
  initial.joints[0].position_rad = params.initial_pan_rad;
  initial.joints[1].position_rad = params.initial_tilt_rad;
  initial.lens.zoom_mm = setup.tracker.zoom_mm;
  initial.lens.focus_dioptre = 0.2;
  // The lens opens at the exposure's reference (f/4 without an exposure model).
  initial.lens.aperture_f_number = params.eyes.reference_f_number > 0.0 ? params.eyes.reference_f_number : 4.0;
  dynamics::HeadPlant plant(params.head, initial);

  GazeLoopResult result;
  result.lens_fit_rms_m = ideal_lens_depth_model(3, 0.1, 1.0).rms_residual;
  Fnv digest;
  std::vector<world::MoverState> movers;
  cv::Mat shown[2];
  bool tracked_known = false;
  Eigen::Vector3d tracked_offset = Eigen::Vector3d::Zero();  // fixated point − walker feet

  const int64_t end_ns = time::s_to_ns(params.duration_s);
  for (int64_t t_ns = 0; t_ns < end_ns; t_ns += frame_ns) {
    const double t = time::ns_to_s(t_ns);
    const dynamics::HeadState head = plant.state();
    const kinematics::EyePoses poses = kinematics::eye_poses(params.geometry, head_angles(head));
    const world::PinholeCamera cam = camera::eye_camera(params.eyes, head.lens.zoom_mm);
    const camera::EyeLens lens{.zoom_mm = head.lens.zoom_mm, .focus_dioptre = head.lens.focus_dioptre,
                               .aperture_f_number = head.lens.aperture_f_number};
    for (int e = 0; e < 2; ++e) {
      const Eigen::Isometry3d& T = e == 0 ? poses.T_world_left_camera : poses.T_world_right_camera;
      const world::Status s = eyes.render(renderer, T, lens, t, shown[e]);
      if (s != world::Status::kOk) {
        throw usage_error("GazeLoop: the eyes cannot be rendered at t = " + std::to_string(t) +
                          " s: " + std::string(world::to_string(s)) + " (check the head's lens ranges and the eye optics)");
      }
    }
    // The walker, truth.
    (void)w.people_at(t, movers);
    const world::MoverState* walker = nullptr;
    for (const auto& m : movers) {
      if (m.id == params.target_id) walker = &m;
    }
    if (walker == nullptr) throw usage_error("GazeLoop: no person with the target id");
    const Eigen::Vector2d ground = walker->position_m.head<2>();
    if (t >= params.cue_start_s && (ground.array() >= params.critical_min_m.array()).all() &&
        (ground.array() <= params.critical_max_m.array()).all()) {
      if (result.first_cue_s < 0) result.first_cue_s = t;
      const bool offset = params.cue_offset_from_s >= 0.0 && t >= params.cue_offset_from_s;
      IntruderCue cue{.track_id = params.target_id, .stamp_ns = t_ns,
                      .ground_m = offset ? Eigen::Vector2d(ground + params.cue_offset_m) : ground,
                      .ground_velocity_mps = walker->velocity_mps.head<2>(), .others = {}};
      if (params.truth_as_other_track) cue.others.emplace_back(params.target_id + 1, ground);
      tracker.cue(cue);
    }

    StereoFrame frame;
    frame.stamp_ns = t_ns;
    frame.left = shown[0];
    frame.right = shown[1];
    frame.head = head;
    frame.left_camera = frame.right_camera = {cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px};
    const GazeOutput out = tracker.step(frame);

    GazeLoopFrame rec;
    rec.t_s = t;
    rec.status = out.status;
    rec.aperture_f_number = head.lens.aperture_f_number;
    const Scalar var = grey_variance(shown[0]);
    rec.left_grey_variance = var.ok() ? var.value : 0.0;
    Eigen::Vector2d chest_px;
    rec.target_in_left_image =
        project(poses.T_world_left_camera, cam.fx_px, walker->position_m + Eigen::Vector3d(0, 0, 1.0),
                &chest_px) &&
        std::fabs(chest_px.x()) < params.eyes.width_px / 2.0 && std::fabs(chest_px.y()) < params.eyes.height_px / 2.0;
    if (out.transition) {
      result.transitions.push_back(*out.transition);
      const GazeTransition& tr = *out.transition;
      if (tr.to == GazeState::kWaiting || tr.to == GazeState::kSaccade) tracked_known = false;
      if (tr.to == GazeState::kPursuit && tr.cause == TransitionCause::kFixated && result.fixated_s < 0) {
        result.fixated_s = t;
      }
      // The template is cut at the left image centre when a gross saccade settles: the truth
      // of the fixated point is where the left optical axis meets the walker.
      if (tr.to == GazeState::kFixation && tr.from == GazeState::kSaccade) {
        world::RayHit hit;
        const Eigen::Vector3d o = poses.T_world_left_camera.translation();
        const Eigen::Vector3d d = poses.T_world_left_camera.linear().col(2);
        if (w.ray_cast(o, d, 100.0, t, hit) == world::Status::kOk && hit.hit &&
            hit.kind == world::Kind::kPerson && hit.id == params.target_id) {
          tracked_known = true;
          tracked_offset = hit.point_m - walker->position_m;
        }
      }
    }
    if (tracked_known) {
      const Eigen::Vector3d p = walker->position_m + tracked_offset;
      rec.tracked_point_known = true;
      rec.true_point_world_m = p;
      const bool l = project(poses.T_world_left_camera, cam.fx_px, p, &rec.true_left_error_px);
      const bool r = project(poses.T_world_right_camera, cam.fx_px, p, &rec.true_right_error_px);
      const Eigen::Vector3d p_neck = poses.T_world_neck.inverse() * p;
      rec.true_depth_m = p_neck.x() - params.geometry.eye_forward_m;
      bool inside = l && r;
      for (const Eigen::Vector2d* e : {&rec.true_left_error_px, &rec.true_right_error_px}) {
        inside = inside && std::fabs(e->x()) < params.eyes.width_px / 2.0 - 8 &&
                 std::fabs(e->y()) < params.eyes.height_px / 2.0 - 8;
      }
      // Hidden: the ray from the left eye to the point meets something else first.
      if (inside) {
        const Eigen::Vector3d o = poses.T_world_left_camera.translation();
        world::RayHit hit;
        inside = w.ray_cast(o, p - o, 100.0, t, hit) == world::Status::kOk && hit.hit &&
                 hit.kind == world::Kind::kPerson && hit.id == params.target_id;
      }
      rec.tracked_point_in_view = inside;
      // The point's own image velocity in the left eye (head still), for diagnostics.
      Eigen::Vector2d a, b;
      const Eigen::Vector3d p2 = p + 0.001 * walker->velocity_mps;
      if (project(poses.T_world_left_camera, cam.fx_px, p, &a) &&
          project(poses.T_world_left_camera, cam.fx_px, p2, &b)) {
        rec.true_own_velocity_px_s = (b - a) / 0.001;
      }
    }
    if (observer) observer(frame, out, rec);
    result.frames.push_back(rec);

    // The plant, each command at its stamp.
    std::size_t next = 0;
    for (int64_t s = t_ns; s < t_ns + frame_ns; s += physics_ns) {
      while (next < out.commands.size() && out.commands[next].stamp_ns <= s) {
        const TimedHeadCommand& c = out.commands[next++];
        (void)plant.set_command(c.command);
        digest.add(c.stamp_ns);
        for (const auto& j : c.command.joints) {
          digest.add(static_cast<int>(j.mode));
          digest.add(j.value);
        }
        digest.add(c.command.lens.zoom_mm);
        digest.add(c.command.lens.focus_dioptre);
        digest.add(c.command.lens.aperture_f_number);
        ++result.command_count;
      }
      plant.step(time::ns_to_s(physics_ns));
    }
  }
  result.command_digest = digest.h;
  result.counters = tracker.counters();
  return result;
}

std::string format_result(const GazeLoopResult& r, bool frames) {
  std::ostringstream os;
  os.precision(4);
  os << "first_cue_s " << r.first_cue_s << "\nfixated_s " << r.fixated_s << "\ncommands "
     << r.command_count << " digest " << std::hex << r.command_digest << std::dec << "\n";
  for (const GazeTransition& t : r.transitions) {
    os << "t " << time::ns_to_s(t.stamp_ns) << " " << to_string(t.from) << " -> " << to_string(t.to)
       << ": " << to_string(t.cause) << " " << t.detail << "\n";
  }
  if (frames) {
    os << "t state vis el_x el_y er_x er_y tl_x tl_y tr_x tr_y depth true_depth inview score\n";
    for (const GazeLoopFrame& f : r.frames) {
      os << f.t_s << " " << to_string(f.status.state) << " " << f.status.target_visible << " "
         << f.status.left_error_px.x() << " " << f.status.left_error_px.y() << " "
         << f.status.right_error_px.x() << " " << f.status.right_error_px.y() << " "
         << f.true_left_error_px.x() << " " << f.true_left_error_px.y() << " "
         << f.true_right_error_px.x() << " " << f.true_right_error_px.y() << " "
         << (f.status.position_valid ? f.status.depth_m : 0.0) << " " << f.true_depth_m << " "
         << f.tracked_point_in_view << " " << f.status.left_score << " N " << f.aperture_f_number << " | " << f.status.left_flow_px_s.x()
         << " " << f.status.left_flow_px_s.y() << " " << f.status.left_filtered_px_s.x() << " "
         << f.status.left_filtered_px_s.y() << " true " << f.true_own_velocity_px_s.x() << " "
         << f.true_own_velocity_px_s.y() << "\n";
    }
  }
  return os.str();
}

}  // namespace argus::gaze
