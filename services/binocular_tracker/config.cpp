#include "services/binocular_tracker/config.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "common/core/error.hpp"
#include "common/core/geometry.hpp"
#include "common/core/time.hpp"

namespace argus::gaze {

namespace {

std::vector<LensSample> calibration_of(const config::BinocularTrackerConfig& cfg) {
  std::vector<LensSample> table;
  for (const auto& s : cfg.lens().calibration()) table.push_back({s.focus_dioptre(), s.zoom_mm(), s.distance_m()});
  return table;
}

PolynomialFit lens_fit(const config::BinocularTrackerConfig& cfg) {
  const auto& l = cfg.lens();
  const int order = static_cast<int>(l.order());
  if (l.calibration_size() == 0) return ideal_lens_depth_model(order, l.focus_min_dioptre(), l.focus_max_dioptre());
  const std::vector<LensSample> table = calibration_of(cfg);
  return fit_bivariate_polynomial(order, table);
}

}  // namespace

kinematics::PanTiltHeadGeometry head_geometry_of(const config::BinocularTrackerConfig& cfg) {
  const auto& h = cfg.head();
  return kinematics::pan_tilt_head_at({h.x_m(), h.y_m(), h.z_m()}, geometry::deg_to_rad(h.yaw_deg()),
                                      dynamics::triclops_head_params().baseline_m, h.tilt_height_m(), h.eye_forward_m());
}

GazeTrackerSetup setup_of(const config::BinocularTrackerConfig& cfg) {
  GazeTrackerSetup s;
  s.geometry = head_geometry_of(cfg);
  s.head = dynamics::triclops_head_params();

  GazeTrackerParams& t = s.tracker;
  t.frame_period_ns = time::s_to_ns(cfg.frame_period_s());
  t.zoom_mm = cfg.zoom_mm();
  t.fixation_position_gain_per_s = cfg.fixation().position_gain_per_s();
  t.fixation_vergence_gain_per_s = cfg.fixation().vergence_gain_per_s();
  t.template_refresh_score = cfg.fixation().template_refresh_score();
  t.cue_max_age_s = cfg.cue_max_age_s();
  t.target_width_m = cfg.fixation().target_width_m();
  t.flow_check_px_s = cfg.pursuit().flow_check_px_s();
  t.fovea_crop_px = static_cast<int>(cfg.fovea_crop_px());

  GazeStateParams& st = s.gaze.state;
  const auto& c = cfg.state();
  st.alpha_min_rad = c.alpha_min_rad();
  st.fixation_tolerance_px = c.fixation_tolerance_px();
  st.vergence_enter_disparity_px = c.vergence_enter_disparity_px();
  st.vergence_exit_disparity_px = c.vergence_exit_disparity_px();
  st.vergence_enter_flow_px_s = c.vergence_enter_flow_px_s();
  st.vergence_exit_flow_px_s = c.vergence_exit_flow_px_s();
  st.lost_timeout_s = c.lost_timeout_s();
  st.saccade_timeout_s = c.saccade_timeout_s();
  st.fixation_timeout_s = c.fixation_timeout_s();
  st.reacquire_on_cross_check = c.reacquire_on_cross_check();

  FixationParams& fx = s.gaze.fixation;
  fx.template_px = static_cast<int>(cfg.fixation().template_px());
  fx.search_radius_px = static_cast<int>(cfg.fixation().search_radius_px());
  fx.min_score = cfg.fixation().min_score();
  fx.acquire_change_grey = cfg.fixation().acquire_change_grey();
  fx.acquire_window_px = static_cast<int>(cfg.fixation().acquire_window_px());
  fx.acquire_min_moved_px = static_cast<int>(cfg.fixation().acquire_min_moved_px());
  fx.max_template_width_px = static_cast<int>(cfg.fixation().max_template_width_px());

  const auto& p = cfg.pursuit();
  s.gaze.target_motion.fovea_px = static_cast<int>(p.fovea_px());
  PursuitParams& pu = s.gaze.pursuit;
  pu.kalman.jerk_psd = p.jerk_psd();
  pu.kalman.velocity_sigma = p.velocity_sigma_px_s();
  pu.kalman.gate_sigma = p.gate_sigma();
  pu.command_period_ns = time::s_to_ns(cfg.command_period_s());
  pu.pan_position_gain_per_s = p.pan_position_gain_per_s();
  pu.tilt_position_gain_per_s = p.tilt_position_gain_per_s();
  pu.vergence.position_gain_per_s = p.vergence_position_gain_per_s();
  pu.vergence.correlation_every_n_frames = static_cast<int>(p.vergence_correlation_every_n_frames());

  const auto& l = cfg.lens();
  s.gaze.auto_focus.focus_min = l.focus_min_dioptre();
  s.gaze.auto_focus.focus_max = l.focus_max_dioptre();
  ApertureClimberParams& ap = s.gaze.aperture;
  ap.min_f_number = l.aperture_min_f();
  ap.max_f_number = l.aperture_max_f();
  ap.initial_step = l.aperture_initial_step();
  ap.min_step = l.aperture_min_step();
  ap.restart_relative_change = l.aperture_restart_relative_change();
  t.aperture_tracking_every_n_frames = static_cast<int>(l.aperture_tracking_every_n_frames());
  t.aperture_tracking_max_step = l.aperture_tracking_max_step();

  s.gaze.cross_check.max_distance_m = cfg.cross_check().max_distance_m();
  s.gaze.cross_check.min_consecutive = static_cast<int>(cfg.cross_check().min_consecutive());

  const PolynomialFit fit = lens_fit(cfg);
  if (fit.status != Status::kOk) {
    throw usage_error("lens.calibration: the table does not determine the order-" + std::to_string(l.order()) +
                      " polynomial (" + std::string(to_string(fit.status)) + ")");
  }
  s.focus_depth_model = fit.polynomial;
  return s;
}

void check_config(const config::BinocularTrackerConfig& cfg, const config::LoadedConfig& loaded) {
  const int64_t frame_ns = time::s_to_ns(cfg.frame_period_s());
  const int64_t command_ns = time::s_to_ns(cfg.command_period_s());
  loaded.check(command_ns > 0 && frame_ns % command_ns == 0, "frame_period_s",
               "must be a whole number of command periods (command_period_s)");
  const auto& st = cfg.state();
  loaded.check(st.vergence_exit_disparity_px() <= st.vergence_enter_disparity_px(), "state.vergence_exit_disparity_px",
               "must not exceed vergence_enter_disparity_px (hysteresis)");
  loaded.check(st.vergence_exit_flow_px_s() <= st.vergence_enter_flow_px_s(), "state.vergence_exit_flow_px_s",
               "must not exceed vergence_enter_flow_px_s (hysteresis)");
  const auto& fx = cfg.fixation();
  loaded.check(fx.template_refresh_score() > fx.min_score(), "fixation.template_refresh_score",
               "must be above fixation.min_score");
  loaded.check(fx.max_template_width_px() >= fx.template_px(), "fixation.max_template_width_px",
               "must be at least fixation.template_px");
  const auto& l = cfg.lens();
  loaded.check(l.focus_min_dioptre() < l.focus_max_dioptre(), "lens.focus_min_dioptre",
               "must be below lens.focus_max_dioptre");
  loaded.check(l.aperture_min_f() < l.aperture_max_f(), "lens.aperture_min_f", "must be below lens.aperture_max_f");
  loaded.check(l.aperture_min_step() <= l.aperture_initial_step(), "lens.aperture_min_step",
               "must not exceed lens.aperture_initial_step");
  for (int i = 0; i < l.calibration_size(); ++i) {
    const auto& s = l.calibration(i);
    const std::string at = "lens.calibration[" + std::to_string(i) + "]";
    loaded.check(s.has_focus_dioptre() && s.has_zoom_mm() && s.has_distance_m(), at,
                 "needs focus_dioptre, zoom_mm and distance_m");
    loaded.check(s.distance_m() > 0, at + ".distance_m", "must be > 0");
  }
  const PolynomialFit fit = lens_fit(cfg);
  const size_t terms = (l.order() + 1) * (l.order() + 2) / 2;
  loaded.check(fit.status == Status::kOk, "lens.calibration",
               "the table does not determine the order-" + std::to_string(l.order()) + " polynomial of eq. (19) (" +
                   std::string(to_string(fit.status)) + "; it needs at least " + std::to_string(terms) +
                   " rows over several focus and zoom settings)");
  // Topics.
  const std::vector<std::pair<const char*, std::string>> topics = {
      {"left_image_topic", cfg.left_image_topic()},   {"right_image_topic", cfg.right_image_topic()},
      {"head_state_topic", cfg.head_state_topic()},   {"command_topic", cfg.command_topic()},
      {"status_topic", cfg.status_topic()}};
  std::set<std::string> seen;
  for (const auto& [field, topic] : topics) {
    loaded.check(!topic.empty(), field, "must not be empty");
    loaded.check(seen.insert(topic).second, field, "'" + topic + "' is already used by another topic field");
  }
  loaded.check(cfg.tracks_topic().empty() == cfg.zone_event_topic().empty(), "zone_event_topic",
               "set tracks_topic and zone_event_topic together (or neither: no cues)");
  // The core's own rules (ranges the proto cannot express, e.g. the α-β stability).
  try {
    const GazeTracker probe(setup_of(cfg));
    (void)probe;
  } catch (const Error& e) {
    loaded.check(false, "(parameters)", e.what());
  }
}

}  // namespace argus::gaze
