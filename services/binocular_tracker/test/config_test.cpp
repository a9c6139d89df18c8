// argus-gaze's config and wire mappings: the proto defaults are the core's defaults, fields
// reach the core, consistency errors name file, line and field, and commands cross the wire to
// the head plant unchanged (argus-dynamics' decoding of what argus-gaze encodes).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/core/error.hpp"
#include "services/binocular_tracker/config.hpp"
#include "services/binocular_tracker/wire.hpp"
#include "services/vehicle_dynamics/node.hpp"

namespace argus::gaze {
namespace {

TEST(GazeConfig, ProtoDefaultsAreTheCoreDefaults) {
  const config::BinocularTrackerConfig cfg;
  const GazeTrackerSetup s = setup_of(cfg);
  const GazeTrackerSetup d;
  const GazeTrackerParams &t = s.tracker, &t0 = d.tracker;
  EXPECT_EQ(t.frame_period_ns, t0.frame_period_ns);
  EXPECT_EQ(t.zoom_mm, t0.zoom_mm);
  EXPECT_EQ(t.fixation_position_gain_per_s, t0.fixation_position_gain_per_s);
  EXPECT_EQ(t.fixation_vergence_gain_per_s, t0.fixation_vergence_gain_per_s);
  EXPECT_EQ(t.template_refresh_score, t0.template_refresh_score);
  EXPECT_EQ(t.cue_max_age_s, t0.cue_max_age_s);
  EXPECT_EQ(t.fovea_crop_px, t0.fovea_crop_px);
  EXPECT_EQ(t.aperture_tracking_every_n_frames, t0.aperture_tracking_every_n_frames);
  EXPECT_EQ(t.aperture_tracking_max_step, t0.aperture_tracking_max_step);
  const GazeStateParams &st = s.gaze.state, &st0 = d.gaze.state;
  EXPECT_EQ(st.alpha_min_rad, st0.alpha_min_rad);
  EXPECT_EQ(st.fixation_tolerance_px, st0.fixation_tolerance_px);
  EXPECT_EQ(st.vergence_enter_disparity_px, st0.vergence_enter_disparity_px);
  EXPECT_EQ(st.vergence_exit_disparity_px, st0.vergence_exit_disparity_px);
  EXPECT_EQ(st.vergence_enter_flow_px_s, st0.vergence_enter_flow_px_s);
  EXPECT_EQ(st.vergence_exit_flow_px_s, st0.vergence_exit_flow_px_s);
  EXPECT_EQ(st.lost_timeout_s, st0.lost_timeout_s);
  EXPECT_EQ(st.saccade_timeout_s, st0.saccade_timeout_s);
  EXPECT_EQ(st.fixation_timeout_s, st0.fixation_timeout_s);
  EXPECT_EQ(st.reacquire_on_cross_check, st0.reacquire_on_cross_check);
  EXPECT_EQ(s.gaze.fixation.template_px, d.gaze.fixation.template_px);
  EXPECT_EQ(s.gaze.fixation.search_radius_px, d.gaze.fixation.search_radius_px);
  EXPECT_EQ(s.gaze.fixation.min_score, d.gaze.fixation.min_score);
  EXPECT_EQ(s.gaze.fixation.acquire_change_grey, d.gaze.fixation.acquire_change_grey);
  EXPECT_EQ(s.gaze.fixation.acquire_window_px, d.gaze.fixation.acquire_window_px);
  EXPECT_EQ(s.gaze.fixation.acquire_min_moved_px, d.gaze.fixation.acquire_min_moved_px);
  EXPECT_EQ(s.gaze.fixation.max_template_width_px, d.gaze.fixation.max_template_width_px);
  EXPECT_EQ(t.target_width_m, t0.target_width_m);
  EXPECT_EQ(t.flow_check_px_s, t0.flow_check_px_s);
  EXPECT_EQ(s.gaze.target_motion.fovea_px, d.gaze.target_motion.fovea_px);
  const PursuitParams &p = s.gaze.pursuit, &p0 = d.gaze.pursuit;
  EXPECT_EQ(p.kalman.jerk_psd, p0.kalman.jerk_psd);
  EXPECT_EQ(p.kalman.velocity_sigma, p0.kalman.velocity_sigma);
  EXPECT_EQ(p.kalman.gate_sigma, p0.kalman.gate_sigma);
  EXPECT_EQ(p.command_period_ns, p0.command_period_ns);
  EXPECT_EQ(p.pan_position_gain_per_s, p0.pan_position_gain_per_s);
  EXPECT_EQ(p.tilt_position_gain_per_s, p0.tilt_position_gain_per_s);
  EXPECT_EQ(p.vergence.position_gain_per_s, p0.vergence.position_gain_per_s);
  EXPECT_EQ(p.vergence.correlation_every_n_frames, p0.vergence.correlation_every_n_frames);
  const ApertureClimberParams &a = s.gaze.aperture, &a0 = d.gaze.aperture;
  EXPECT_EQ(a.min_f_number, a0.min_f_number);
  EXPECT_EQ(a.max_f_number, a0.max_f_number);
  EXPECT_EQ(a.initial_step, a0.initial_step);
  EXPECT_EQ(a.min_step, a0.min_step);
  EXPECT_EQ(a.restart_relative_change, a0.restart_relative_change);
  EXPECT_EQ(s.gaze.cross_check.max_distance_m, d.gaze.cross_check.max_distance_m);
  EXPECT_EQ(s.gaze.cross_check.min_consecutive, d.gaze.cross_check.min_consecutive);
  // The lens: the config's focus range (the plant's ideal lens over 1-10 m), not the core's
  // whole axis; the default model is the ideal lens fitted over it.
  EXPECT_EQ(s.gaze.auto_focus.focus_min, 0.1);
  EXPECT_EQ(s.gaze.auto_focus.focus_max, 1.0);
  EXPECT_EQ(s.focus_depth_model.coefficients(), ideal_lens_depth_model(3, 0.1, 1.0).polynomial.coefficients());
  EXPECT_NO_THROW(GazeTracker{s});
}

TEST(GazeConfig, HeadGeometryIsTheDynamicsHead) {
  config::BinocularTrackerConfig g;
  g.mutable_head()->set_x_m(1.5);
  g.mutable_head()->set_y_m(-12);
  g.mutable_head()->set_z_m(1.5);
  g.mutable_head()->set_yaw_deg(90);
  config::VehicleDynamicsConfig d;
  d.mutable_head()->set_x_m(1.5);
  d.mutable_head()->set_y_m(-12);
  d.mutable_head()->set_z_m(1.5);
  d.mutable_head()->set_yaw_deg(90);
  const kinematics::PanTiltHeadGeometry a = head_geometry_of(g), b = dynamics::head_geometry(d);
  EXPECT_TRUE(a.T_world_base.isApprox(b.T_world_base, 1e-12));
  EXPECT_EQ(a.baseline_m, b.baseline_m);
  EXPECT_EQ(a.tilt_height_m, b.tilt_height_m);
  EXPECT_EQ(a.eye_forward_m, b.eye_forward_m);
}

std::string check_error(const std::string& text) {
  const std::string path = testing::TempDir() + "gaze_config_test.pbtxt";
  std::ofstream(path) << text;
  config::BinocularTrackerConfig cfg;
  config::LoadedConfig loaded;
  try {
    config::load(path, {}, &cfg, &loaded);
    check_config(cfg, loaded);
  } catch (const Error& e) {
    std::filesystem::remove(path);
    return e.what();
  }
  std::filesystem::remove(path);
  return "";
}

TEST(GazeConfig, ConsistencyErrorsNameFileLineAndField) {
  EXPECT_EQ(check_error("name: \"g\"\n"), "");
  std::string e = check_error("name: \"g\"\nframe_period_s: 0.045\n");
  EXPECT_NE(e.find("gaze_config_test.pbtxt:2"), std::string::npos) << e;
  EXPECT_NE(e.find("frame_period_s"), std::string::npos) << e;
  e = check_error("state {\n  vergence_enter_disparity_px: 1\n  vergence_exit_disparity_px: 2\n}\n");
  EXPECT_NE(e.find("state.vergence_exit_disparity_px"), std::string::npos) << e;
  e = check_error("fixation { min_score: 0.95 }\n");
  EXPECT_NE(e.find("fixation.template_refresh_score"), std::string::npos) << e;
  e = check_error("fixation { template_px: 48 max_template_width_px: 40 }\n");
  EXPECT_NE(e.find("fixation.max_template_width_px"), std::string::npos) << e;
  e = check_error("lens { aperture_min_f: 8 aperture_max_f: 4 }\n");
  EXPECT_NE(e.find("lens.aperture_min_f"), std::string::npos) << e;
  // Three rows at one zoom cannot determine a cubic in (focus, zoom).
  e = check_error(
      "lens {\n  calibration { focus_dioptre: 0.1 zoom_mm: 25 distance_m: 10 }\n"
      "  calibration { focus_dioptre: 0.5 zoom_mm: 25 distance_m: 2 }\n"
      "  calibration { focus_dioptre: 1 zoom_mm: 25 distance_m: 1 }\n}\n");
  EXPECT_NE(e.find("lens.calibration"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 10 rows"), std::string::npos) << e;
  e = check_error("lens { calibration { focus_dioptre: 0.1 zoom_mm: 25 } }\n");
  EXPECT_NE(e.find("lens.calibration[0]"), std::string::npos) << e;
  e = check_error("status_topic: \"head/command\"\n");
  EXPECT_NE(e.find("status_topic"), std::string::npos) << e;
  e = check_error("tracks_topic: \"\"\n");
  EXPECT_NE(e.find("zone_event_topic"), std::string::npos) << e;
  e = check_error("pursuit { jerk_psd: -1 }\n");
  EXPECT_NE(e.find("pursuit.jerk_psd"), std::string::npos) << e;
}

TEST(GazeConfig, ACalibrationTableIsFitted) {
  config::BinocularTrackerConfig cfg;
  cfg.mutable_lens()->set_order(2);
  for (double f : {0.1, 0.3, 0.5, 0.7, 1.0}) {
    for (double z : {12.5, 40.0, 75.0}) {
      auto* row = cfg.mutable_lens()->add_calibration();
      row->set_focus_dioptre(f);
      row->set_zoom_mm(z);
      row->set_distance_m(2.0 + 3.0 * f + 0.01 * z);  // an exact quadratic (a linear) model
    }
  }
  const GazeTrackerSetup s = setup_of(cfg);
  EXPECT_NEAR(s.focus_depth_model.evaluate(0.4, 30.0).value, 2.0 + 1.2 + 0.3, 1e-9);
}

TEST(GazeWire, CommandsReachThePlantUnchanged) {
  TimedHeadCommand c;
  c.stamp_ns = 123'450'000;
  c.command.joints[0] = {dynamics::JointMode::kVelocity, 0.25};
  c.command.joints[1] = {dynamics::JointMode::kVelocity, -0.125};
  c.command.joints[2] = {dynamics::JointMode::kVelocity, 0.0625};
  c.command.joints[3] = {dynamics::JointMode::kVelocity, -0.5};
  c.command.lens = {25.0, 0.25, 4.0};
  msg::HeadCommand m;
  to_msg(c, m);
  EXPECT_EQ(m.header().stamp_ns(), c.stamp_ns);
  dynamics::HeadCommand back;
  ASSERT_TRUE(dynamics::from_msg(m, dynamics::HeadState{}, back));
  for (size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(back.joints[j].mode, c.command.joints[j].mode);
    EXPECT_EQ(back.joints[j].value, c.command.joints[j].value);
  }
  EXPECT_EQ(back.lens.zoom_mm, 25.0);
  EXPECT_EQ(back.lens.focus_dioptre, 0.25);  // 1 / (1 / 0.25) is exact for a power of two
  EXPECT_EQ(back.lens.aperture_f_number, 4.0);
  // Focused at infinity: 0 dpt travels as +inf m and comes back as 0 dpt.
  c.command.lens.focus_dioptre = 0.0;
  to_msg(c, m);
  EXPECT_TRUE(std::isinf(m.focus_m()));
  ASSERT_TRUE(dynamics::from_msg(m, dynamics::HeadState{}, back));
  EXPECT_EQ(back.lens.focus_dioptre, 0.0);
  // Position mode (a saccade) on every joint.
  c.command.joints.fill({dynamics::JointMode::kPosition, 0.5});
  to_msg(c, m);
  EXPECT_EQ(m.mode(), msg::JOINT_POSITION);
}

TEST(GazeWire, HeadStateFromTheWire) {
  msg::HeadState m;
  m.pan_rad(0.5);
  m.tilt_rad(-0.25);
  m.vergence_left_rad(0.125);
  m.vergence_right_rad(0.0625);
  m.pan_rate_rps(1.0);
  m.zoom_mm(25);
  m.focus_m(4.0);
  m.aperture_f(5.6);
  const dynamics::HeadState s = from_msg(m);
  EXPECT_EQ(s.joints[0].position_rad, 0.5);
  EXPECT_EQ(s.joints[1].position_rad, -0.25);
  EXPECT_EQ(s.joints[2].position_rad, 0.125);
  EXPECT_EQ(s.joints[3].position_rad, 0.0625);
  EXPECT_EQ(s.joints[0].velocity_rad_s, 1.0);
  EXPECT_EQ(s.lens.focus_dioptre, 0.25);
  EXPECT_EQ(s.lens.aperture_f_number, 5.6);
  m.focus_m(std::numeric_limits<double>::infinity());
  EXPECT_EQ(from_msg(m).lens.focus_dioptre, 0.0);
}

TEST(GazeWire, StatusCarriesTheTransitionAndItsCause) {
  GazeOutput out;
  out.status.state = GazeState::kPursuit;
  out.status.track_id = 7;
  out.status.frame_ok = true;
  out.status.left_error_px = {1.5, -2.0};
  out.status.depth_m = 5.25;
  out.transition = GazeTransition{.from = GazeState::kFixation, .to = GazeState::kPursuit,
                                  .cause = TransitionCause::kFixated, .stamp_ns = 40, .detail = "errors 1.2, 0.8 px"};
  GazeTrackerCounters c;
  c.frames = 12;
  msg::GazeStatus m;
  to_msg(out, c, 48, m);
  EXPECT_EQ(m.state(), msg::GAZE_PURSUIT);
  EXPECT_EQ(name_of(m.state()), "pursuit");
  EXPECT_EQ(m.previous_state(), msg::GAZE_FIXATION);
  EXPECT_TRUE(m.transitioned());
  EXPECT_EQ(m.cause(), std::string(to_string(TransitionCause::kFixated)));
  EXPECT_EQ(m.detail(), "errors 1.2, 0.8 px");
  EXPECT_EQ(m.left_error_px().x(), 1.5);
  EXPECT_EQ(m.depth_m(), 5.25);
  EXPECT_EQ(m.frames(), 12u);
  EXPECT_EQ(m.commands(), 48u);
  out.transition.reset();
  to_msg(out, c, 48, m);
  EXPECT_FALSE(m.transitioned());
  EXPECT_EQ(m.cause(), "");
}

}  // namespace
}  // namespace argus::gaze
