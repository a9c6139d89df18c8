#include "services/binocular_tracker/report/gaze_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/core/format.hpp"
#include "common/core/statistics.hpp"
#include "common/core/time.hpp"
#include "common/viz/line_plot.hpp"
#include "common/world/thin_lens.hpp"

namespace argus::gaze::report {
namespace {

using format::fixed;

bool pursuing(const std::string& state) { return state == "pursuit" || state == "vergence"; }

const world::MoverState* person(const std::vector<world::MoverState>& people, uint32_t id) {
  for (const auto& m : people) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

/// D of eq. (21) from the eye poses alone: the vergence joints turn the eyes about the neck's
/// z axis, so an eye's optical y axis (down) is −z of the neck; the baseline is the neck's y
/// (left eye at +y); D is the distance from the baseline along the neck's x.
double depth_from_baseline(const GazeFrame& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d l = f.T_world_left.translation(), r = f.T_world_right.translation();
  const Eigen::Vector3d z = -f.T_world_left.linear().col(1);
  const Eigen::Vector3d y = (l - r).normalized();
  const Eigen::Vector3d x = y.cross(z).normalized();
  return (p - 0.5 * (l + r)).dot(x);
}

double worst(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return std::max(a.norm(), b.norm()); }

viz::Series series(std::string label, cv::Scalar colour, int thickness_px = 2) {
  viz::Series s;
  s.label = std::move(label);
  s.colour = colour;
  s.thickness_px = thickness_px;
  return s;
}

viz::PlotOptions panel(std::string title, std::string x_label, std::string y_label) {
  viz::PlotOptions o;
  o.width_px = 720;
  o.height_px = 420;
  o.title = std::move(title);
  o.x_label = std::move(x_label);
  o.y_label = std::move(y_label);
  return o;
}

}  // namespace

GazeSummary summarize(const GazeLog& log, const world::World* world, uint32_t intruder_id) {
  GazeSummary s;
  s.frames = log.frames.size();
  s.truth = world != nullptr;
  std::vector<world::MoverState> people;
  uint32_t id = 0;  // the person fixated at the last gross saccade
  bool acquiring = false;  // a gross saccade ended; its first match not seen yet
  double measured_sum = 0, depth_sum = 0;
  std::vector<double> on_target_errors, depth_errors, focus_errors;
  size_t measured_n = 0;
  for (const GazeFrame& f : log.frames) {
    const double t = time::ns_to_s(f.stamp_ns);
    if (!f.frame_ok) ++s.bad_frames;
    if (f.cross_check_flagged) ++s.cross_check_flags;
    if (f.transitioned) {
      ++s.transitions;
      if (f.previous_state == "waiting" && f.state == "saccade" && s.first_cue_s < 0) s.first_cue_s = t;
      if (f.previous_state == "fixation" && pursuing(f.state) && s.fixated_s < 0) s.fixated_s = t;
      const bool was_tracking = f.previous_state == "fixation" || pursuing(f.previous_state);
      if (was_tracking && f.state == "waiting") ++s.losses;
      if (was_tracking && f.state == "saccade") ++s.reacquisitions;
    }
    FrameTruth truth;
    const bool geometry = world != nullptr && f.head_known && f.cameras_known && f.fx_px > 0 && f.fy_px > 0;
    if (f.transitioned && f.previous_state == "saccade" && f.state == "fixation") {
      id = intruder_id;
      acquiring = intruder_id == 0;
    }
    const bool tracking = f.state == "fixation" || pursuing(f.state);
    if (geometry && tracking && f.target_visible) {
      // The ray through the matched pixel of the left eye.
      const Eigen::Vector3d ray_camera(f.left_error_px.x() / f.fx_px, f.left_error_px.y() / f.fy_px, 1.0);
      world::RayHit hit;
      const bool hit_something =
          world->ray_cast(f.T_world_left.translation(), f.T_world_left.linear() * ray_camera, 100.0, t, hit) ==
              world::Status::kOk &&
          hit.hit;
      // Without the world's intruder: the person fixated is the one under the first match
      // after the gross saccade (the tracker acquires the target beside the centre when the
      // saccade landed beside it); a first match on no person leaves nobody to be on.
      if (acquiring) {
        acquiring = false;
        id = hit_something && hit.kind == world::Kind::kPerson ? hit.id : 0;
      }
      truth.known = true;
      truth.person_id = id;
      if (hit_something) {
        truth.on_target = id != 0 && hit.kind == world::Kind::kPerson && hit.id == id;
        truth.point_m = hit.point_m;
        truth.depth_m = depth_from_baseline(f, hit.point_m);
      }
    }
    if (s.person_id == 0) s.person_id = id;
    if (pursuing(f.state) && f.frame_ok) {
      ++s.pursuit_frames;
      if (f.target_visible) {
        const double e = worst(f.left_error_px, f.right_error_px);
        s.max_measured_error_px = std::max(s.max_measured_error_px, e);
        measured_sum += e;
        ++measured_n;
        if (truth.known) {
          ++s.truth_frames;
          if (!truth.on_target) {
            ++s.off_target_frames;
          } else {
            s.max_on_target_error_px = std::max(s.max_on_target_error_px, e);
            on_target_errors.push_back(e);
            if (f.position_valid && truth.depth_m >= 3.0 && truth.depth_m <= 8.0) {
              ++s.depth_frames;
              const double d = std::fabs(f.depth_m - truth.depth_m) / truth.depth_m;
              s.max_depth_error = std::max(s.max_depth_error, d);
              depth_errors.push_back(d);
              depth_sum += d;
            }
            if (s.fixated_s >= 0 && t >= s.fixated_s + kFocusSettleS && f.lens_zoom_mm > 0) {
              const double z = (f.T_world_left.inverse() * truth.point_m).z();
              const world::ThinLens lens{.focal_length_mm = f.lens_zoom_mm, .f_number = f.lens_f_number,
                                         .focus_dioptre = f.lens_focus_dioptre,
                                         .pixel_pitch_mm = f.lens_zoom_mm / f.fx_px};
              if (z > 0 && world::check(lens) == world::Status::kOk) {
                ++s.focus_frames;
                if (world::in_depth_of_field(lens, kFocusCirclePx, z)) ++s.focus_in_field_frames;
                const double fe = std::fabs(f.lens_focus_dioptre - 1.0 / z);
                s.max_focus_error_dpt = std::max(s.max_focus_error_dpt, fe);
                focus_errors.push_back(fe);
              }
            }
          }
        }
      }
    }
    if (world != nullptr) s.per_frame.push_back(truth);
    s.final_state = f.state;
  }
  if (measured_n > 0) s.mean_measured_error_px = measured_sum / static_cast<double>(measured_n);
  if (s.depth_frames > 0) s.mean_depth_error = depth_sum / static_cast<double>(s.depth_frames);
  s.p95_depth_error = percentile(depth_errors, 0.95);
  s.p95_focus_error_dpt = percentile(focus_errors, 0.95);
  if (!on_target_errors.empty()) {
    double sum = 0;
    for (double e : on_target_errors) sum += e;
    s.mean_on_target_error_px = sum / static_cast<double>(on_target_errors.size());
  }
  s.p95_on_target_error_px = percentile(on_target_errors, 0.95);
  const double start = log.first_intrusion_s >= 0 ? log.first_intrusion_s : s.first_cue_s;
  if (s.fixated_s >= 0 && start >= 0) s.fixation_delay_s = s.fixated_s - start;
  if (world != nullptr && s.person_id != 0) {
    for (const GazeFrame& f : log.frames) {
      if (world->people_at(time::ns_to_s(f.stamp_ns), people) != world::Status::kOk) continue;
      if (const world::MoverState* who = person(people, s.person_id)) s.person_path_m.push_back(who->position_m.head<2>());
    }
  }
  return s;
}

std::string format_summary(const GazeSummary& s, const GazeLog& log) {
  std::ostringstream out;
  out << "result: " << (s.fixated_s >= 0 ? "fixated" : "not fixated") << "\n";
  out << "frames: " << s.frames << " (" << s.bad_frames << " bad), head commands: " << log.commands << "\n";
  out << "intrusions: " << log.intrusions;
  if (log.first_intrusion_s >= 0) out << ", first at " << fixed(log.first_intrusion_s, 2) << " s";
  out << "\n";
  if (s.first_cue_s >= 0) out << "first_cue_s: " << fixed(s.first_cue_s, 2) << "\n";
  if (s.fixated_s >= 0) out << "fixated_s: " << fixed(s.fixated_s, 2) << "\n";
  if (s.fixation_delay_s >= 0) out << "fixation_delay_s: " << fixed(s.fixation_delay_s, 2) << "\n";
  out << "pursuit_frames: " << s.pursuit_frames << "\n";
  out << "max_measured_error_px: " << fixed(s.max_measured_error_px, 2) << " (mean " << fixed(s.mean_measured_error_px, 2)
      << ", the correlation's own error in pursuit)\n";
  if (s.truth) {
    out << "truth_frames: " << s.truth_frames << " (visible pursuit frames whose match was checked)\n";
    out << "off_target_frames: " << s.off_target_frames << " (the matched pixel's ray misses person " << s.person_id
        << ")\n";
    out << "max_on_target_error_px: " << fixed(s.max_on_target_error_px, 2) << " (mean "
        << fixed(s.mean_on_target_error_px, 2) << ")\n";
    out << "p95_on_target_error_px: " << fixed(s.p95_on_target_error_px, 2) << "\n";
    out << "depth_frames: " << s.depth_frames << " (true depth 3-8 m)\n";
    out << "max_depth_error: " << fixed(100.0 * s.max_depth_error, 2) << " % (mean "
        << fixed(100.0 * s.mean_depth_error, 2) << " %, p95 " << fixed(100.0 * s.p95_depth_error, 2) << " %)\n";
    out << "focus_frames: " << s.focus_frames << " (on-target pursuit frames from " << fixed(kFocusSettleS, 1)
        << " s after the fixation)\n";
    if (s.focus_frames > 0) {
      out << "focus_in_depth_of_field: "
          << fixed(100.0 * static_cast<double>(s.focus_in_field_frames) / static_cast<double>(s.focus_frames), 1)
          << " % (the target within the lens' depth of field for a " << fixed(kFocusCirclePx, 0)
          << " px circle; focus error p95 " << fixed(s.p95_focus_error_dpt, 3) << " dpt, max "
          << fixed(s.max_focus_error_dpt, 3) << " dpt)\n";
    }
  } else {
    out << "note: no --world given: no ground truth (true error and depth error not computed)\n";
  }
  out << "losses: " << s.losses << " (fixation, pursuit or vergence back to waiting)\n";
  out << "reacquisitions: " << s.reacquisitions << " (a new gross saccade while tracking: the cross-check failed)\n";
  out << "cross_check_flags: " << s.cross_check_flags << "\n";
  out << "final_state: " << s.final_state << "\n";
  out << "transitions: " << s.transitions << "\n";
  for (const GazeFrame& f : log.frames) {
    if (!f.transitioned) continue;
    out << "  " << fixed(time::ns_to_s(f.stamp_ns), 2) << " s  " << f.previous_state << " -> " << f.state << "  ("
        << f.cause << (f.detail.empty() ? "" : ": " + f.detail) << ")\n";
  }
  return out.str();
}

const std::vector<std::string>& state_names() {
  static const std::vector<std::string> names{"waiting", "saccade", "micro-saccade", "fixation", "pursuit", "vergence"};
  return names;
}

cv::Mat draw_report(const GazeLog& log, const GazeSummary& s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 1. The ground plane: the fixated person's path (truth) and the head's estimate.
  std::vector<viz::Series> ground;
  viz::Series truth_path = series("person " + std::to_string(s.person_id) + " (truth)", cv::Scalar{60, 160, 60});
  for (const Eigen::Vector2d& p : s.person_path_m) {
    truth_path.x.push_back(p.x());
    truth_path.y.push_back(p.y());
  }
  viz::Series estimate = series("head's estimate", cv::Scalar{40, 40, 220});
  for (const GazeFrame& f : log.frames) {
    estimate.x.push_back(f.position_valid ? f.target_world_m.x() : nan);
    estimate.y.push_back(f.position_valid ? f.target_world_m.y() : nan);
  }
  if (!truth_path.x.empty()) ground.push_back(truth_path);
  ground.push_back(estimate);
  if (log.head_base_m.allFinite()) {
    viz::Series head = series("head", cv::Scalar(0, 0, 0), 8);
    head.x = {log.head_base_m.x()};
    head.y = {log.head_base_m.y()};
    ground.push_back(head);
  }
  const cv::Mat a = viz::plot_lines(ground, panel("target on the ground plane", "world x [m]", "world y [m]"));
  // 2. Fixation error over time.
  viz::Series measured = series("measured (NCC), worse eye", cv::Scalar{60, 160, 60});
  viz::Series off_target = series("off the target (truth)", cv::Scalar{0, 140, 255}, 6);
  std::vector<double> times;
  for (size_t i = 0; i < log.frames.size(); ++i) {
    const GazeFrame& f = log.frames[i];
    const double t = time::ns_to_s(f.stamp_ns);
    times.push_back(t);
    const bool tracking = f.state == "fixation" || pursuing(f.state);
    measured.x.push_back(t);
    measured.y.push_back(tracking && f.target_visible ? worst(f.left_error_px, f.right_error_px) : nan);
    if (!s.per_frame.empty()) {
      const FrameTruth& tr = s.per_frame[i];
      off_target.x.push_back(t);
      off_target.y.push_back(tr.known && !tr.on_target ? worst(f.left_error_px, f.right_error_px) : nan);
    }
  }
  std::vector<viz::Series> errors{measured};
  if (!off_target.x.empty()) errors.push_back(off_target);
  if (!times.empty()) {
    viz::Series limit = series("5 px", cv::Scalar(150, 150, 150), 1);
    limit.x = {times.front(), times.back()};
    limit.y = {5.0, 5.0};
    errors.push_back(limit);
  }
  viz::PlotOptions error_panel = panel("fixation error", "t [s]", "px");
  error_panel.y_from_zero = true;
  const cv::Mat b = viz::plot_lines(errors, error_panel);
  // 3. Depth.
  viz::Series depth = series("estimated D", cv::Scalar{40, 40, 220});
  viz::Series true_depth = series("true D", cv::Scalar{60, 160, 60});
  // The lens' focused distance (head state), while tracking and nearer than 20 m (infinity
  // has no place on the depth axis).
  viz::Series focused = series("focused at (lens)", cv::Scalar{200, 120, 30}, 1);
  for (size_t i = 0; i < log.frames.size(); ++i) {
    const GazeFrame& f = log.frames[i];
    depth.x.push_back(times[i]);
    depth.y.push_back(f.position_valid ? f.depth_m : nan);
    const bool tracking = f.state == "fixation" || pursuing(f.state);
    focused.x.push_back(times[i]);
    focused.y.push_back(tracking && f.head_known && f.lens_focus_dioptre > 0.05 ? 1.0 / f.lens_focus_dioptre : nan);
    if (!s.per_frame.empty()) {
      true_depth.x.push_back(times[i]);
      true_depth.y.push_back(s.per_frame[i].on_target ? s.per_frame[i].depth_m : nan);
    }
  }
  std::vector<viz::Series> depths{depth};
  if (!true_depth.x.empty()) depths.push_back(true_depth);
  depths.push_back(focused);
  viz::PlotOptions depth_panel = panel("depth from the baseline", "t [s]", "m");
  depth_panel.y_from_zero = true;
  const cv::Mat c = viz::plot_lines(depths, depth_panel);
  // 4. The state over time (0 waiting ... 5 vergence).
  const std::vector<std::string>& names = state_names();
  viz::Series state = series("0 waiting 1 saccade 2 usaccade 3 fixation 4 pursuit 5 vergence", cv::Scalar{120, 60, 20});
  for (size_t i = 0; i < log.frames.size(); ++i) {
    const auto it = std::find(names.begin(), names.end(), log.frames[i].state);
    state.x.push_back(times[i]);
    state.y.push_back(static_cast<double>(it - names.begin()));
  }
  viz::PlotOptions state_panel = panel("gaze state", "t [s]", "state");
  state_panel.y_min = -0.5;
  state_panel.y_max = 5.5;
  const cv::Mat d = viz::plot_lines({state}, state_panel);
  cv::Mat top, bottom, out;
  cv::hconcat(a, b, top);
  cv::hconcat(c, d, bottom);
  cv::vconcat(top, bottom, out);
  return out;
}

}  // namespace argus::gaze::report
