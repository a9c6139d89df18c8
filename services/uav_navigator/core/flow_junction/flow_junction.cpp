#include "services/uav_navigator/core/flow_junction/flow_junction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "services/uav_navigator/core/mission/mission.hpp"

namespace argus::nav {

namespace {

// Band index 0..6 of Table 2/3 for a position x [px] in an image `width_px` wide: 0 is
// "< 55", 3 is the centre band "75 ≤ x ≤ 85", 6 is "> 105". The inequalities are the seed's:
// strict on the outer side of the left bands, inclusive on the right bands.
int band_of(double x_px, int width_px, const YawTable& t) {
  const double w = static_cast<double>(width_px);
  const auto e = [&](int i) { return t.edges_frac[static_cast<size_t>(i)] * w; };
  if (x_px < e(0)) return 0;
  if (x_px < e(1)) return 1;
  if (x_px < e(2)) return 2;
  if (x_px <= e(3)) return 3;
  if (x_px <= e(4)) return 4;
  if (x_px <= e(5)) return 5;
  return 6;
}

// Signed correction of a band, seed sign (negative for the left bands, as Table 2 writes it).
double seed_table_value(int band, const YawTable& t) {
  switch (band) {
    case 0: return -t.corrections_rad[0];
    case 1: return -t.corrections_rad[1];
    case 2: return -t.corrections_rad[2];
    case 3: return 0.0;
    case 4: return t.corrections_rad[2];
    case 5: return t.corrections_rad[1];
    default: return t.corrections_rad[0];
  }
}

void require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw usage_error("flow_junction params: " + field + " " + why);
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

// Median of the first n values (n >= 1); the upper median for even n.
double median_of(std::array<double, 32> values, size_t n) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

}  // namespace

double psi_p1_rad(double centre_px, int width_px, const YawTable& table) {
  // Seed 002 Table 2 gives −7° for C_c < 55 (a free area on the left; seed yaw positive to the
  // right). argus yaw is positive to the left: the sign is flipped (see the header).
  return -seed_table_value(band_of(centre_px, width_px, table), table);
}

double psi_p2_rad(double expected_centre_px, int width_px, const YawTable& table) {
  // Seed 002 Table 3 gives +7° for C_e < 55 (the obstacles are on the left: turn right, which
  // is positive in the seed's yaw and negative in argus yaw).
  return seed_table_value(band_of(expected_centre_px, width_px, table), table);
}

double expected_centre_px(const vision::TemplateScan& scan, int template_width_px, int step_px) {
  double sum = 0.0, weighted = 0.0;
  for (size_t i = 0; i < scan.sums.size(); ++i) {
    sum += scan.sums[i];
    weighted += static_cast<double>(i) * static_cast<double>(step_px) * scan.sums[i];
  }
  const double start = sum > 0.0 ? weighted / sum
                                 : 0.5 * static_cast<double>(step_px) * static_cast<double>(scan.sums.size() - 1);
  return start + 0.5 * static_cast<double>(template_width_px - 1);
}

JunctionTest junction_test(double v_ml, double v_mr, double threshold_tl, double ratio_limit) {
  JunctionTest t;
  // Table 4: ratio = v_mR/v_mL when that is ≥ 1, else v_mL/v_mR: the larger over the smaller.
  const double hi = std::max(v_ml, v_mr), lo = std::min(v_ml, v_mr);
  if (hi <= 0.0) t.ratio = 1.0;
  else if (lo <= 0.0) t.ratio = std::numeric_limits<double>::infinity();
  else t.ratio = hi / lo;
  t.below_threshold = v_ml < threshold_tl && v_mr < threshold_tl;
  t.junction = t.below_threshold && t.ratio < ratio_limit;
  return t;
}

std::string_view to_string(JunctionAction a) {
  switch (a) {
    case JunctionAction::kStraight: return "straight";
    case JunctionAction::kLeft: return "left";
    case JunctionAction::kRight: return "right";
  }
  return "unknown";
}

ActionChoice choose_action(const Eigen::Vector2d& position_m, double yaw_rad, const Goal& goal,
                           double lookahead_m, double turn_angle_rad) {
  ActionChoice c;
  const Eigen::Vector2d g(goal.x_m, goal.y_m);
  const double headings[3] = {yaw_rad, yaw_rad + turn_angle_rad, yaw_rad - turn_angle_rad};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d p = position_m + lookahead_m * Eigen::Vector2d(std::cos(headings[i]), std::sin(headings[i]));
    c.distance_m[static_cast<size_t>(i)] = (g - p).norm();
  }
  int best = 0;
  for (int i = 1; i < 3; ++i) {
    if (c.distance_m[static_cast<size_t>(i)] < c.distance_m[static_cast<size_t>(best)]) best = i;
  }
  c.action = static_cast<JunctionAction>(best);
  return c;
}

std::string_view to_string(FlowJunctionState s) {
  switch (s) {
    case FlowJunctionState::kCruise: return "cruise";
    case FlowJunctionState::kAdvance: return "advance";
    case FlowJunctionState::kTurn: return "turn";
  }
  return "unknown";
}

void validate(const FlowJunctionParams& p) {
  require(p.downscale >= 1 && p.downscale <= 16, "downscale", "must be in [1, 16]");
  require(p.flow_frame_gap >= 1 && p.flow_frame_gap <= 50, "flow_frame_gap", "must be in [1, 50]");
  require(finite_positive(p.hs.alpha), "hs.alpha", "must be > 0");
  require(p.hs.iterations >= 1, "hs.iterations", "must be >= 1");
  require(std::isfinite(p.strip_top_frac) && std::isfinite(p.strip_bottom_frac) && p.strip_top_frac >= 0.0 &&
              p.strip_top_frac < p.strip_bottom_frac && p.strip_bottom_frac <= 1.0,
          "strip_top_frac/strip_bottom_frac", "must satisfy 0 <= top < bottom <= 1");
  require(std::isfinite(p.template_width_frac) && p.template_width_frac > 0.0 && p.template_width_frac <= 1.0,
          "template_width_frac", "must be in (0, 1]");
  require(p.template_step_px >= 1, "template_step_px", "must be >= 1");
  for (size_t i = 0; i < p.table.edges_frac.size(); ++i) {
    require(std::isfinite(p.table.edges_frac[i]) && (i == 0 || p.table.edges_frac[i] > p.table.edges_frac[i - 1]),
            "table.edges_frac", "must be finite and increasing");
  }
  for (double c : p.table.corrections_rad) require(std::isfinite(c), "table.corrections_rad", "must be finite");
  require(finite_positive(p.junction_threshold), "junction_threshold", "(T_L) must be > 0");
  require(std::isfinite(p.junction_ratio_limit) && p.junction_ratio_limit >= 1.0, "junction_ratio_limit",
          "must be >= 1");
  require(p.statistics_median >= 1 && p.statistics_median <= 32, "statistics_median", "must be in [1, 32]");
  require(p.junction_confirm_frames >= 1, "junction_confirm_frames", "must be >= 1");
  require(p.warmup_frames >= 0, "warmup_frames", "must be >= 0");
  require(finite_positive(p.cruise_speed_mps), "cruise_speed_mps", "must be > 0");
  require(finite_positive(p.cruise_altitude_m), "cruise_altitude_m", "must be > 0");
  require(finite_positive(p.turn_angle_rad) && p.turn_angle_rad < std::numbers::pi, "turn_angle_rad",
          "must be in (0, pi)");
  require(finite_positive(p.decision_lookahead_m), "decision_lookahead_m", "must be > 0");
  require(std::isfinite(p.turn_advance_m) && p.turn_advance_m >= 0.0, "turn_advance_m", "must be >= 0");
  require(std::isfinite(p.rearm_distance_m) && p.rearm_distance_m >= 0.0, "rearm_distance_m", "must be >= 0");
  require(finite_positive(p.turn_done_tolerance_rad), "turn_done_tolerance_rad", "must be > 0");
  require(std::isfinite(p.post_turn_distance_m) && p.post_turn_distance_m >= 0.0, "post_turn_distance_m",
          "must be >= 0");
}

FlowJunction::FlowJunction(const FlowJunctionParams& params) : params_(params) { validate(params_); }

void FlowJunction::reset() {
  state_ = FlowJunctionState::kCruise;
  have_prev_small_ = have_prev_flow_ = false;
  cruise_frames_ = junction_streak_ = hist_n_ = hist_next_ = 0;
  disarmed_ = post_turn_ = have_last_yaw_ = have_leg_ = false;
  frames_since_flow_ = 0;
  diag_ = {};
}

void FlowJunction::check_frame(const cv::Mat& frame) {
  if (frame.empty()) throw usage_error("flow_junction: empty frame");
  if (frame.type() != CV_8UC1 && frame.type() != CV_8UC3) {
    throw usage_error("flow_junction: the frame must be CV_8UC1 (grey) or CV_8UC3 (BGR)");
  }
  if (frame_size_.width == 0) {
    if (frame.cols < 8 * params_.downscale || frame.rows < 8 * params_.downscale) {
      throw usage_error("flow_junction: frame too small for the downscale");
    }
    frame_size_ = frame.size();
  } else if (frame.size() != frame_size_) {
    throw usage_error("flow_junction: the frame size changed");
  }
}

void FlowJunction::prepare(const cv::Mat& frame) {
  const cv::Mat* grey = &frame;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey_, cv::COLOR_BGR2GRAY);
    grey = &grey_;
  }
  // Seed 002 §3.2: the grey image resized to a quarter (area averaging: no aliasing).
  cv::resize(*grey, small_, cv::Size(frame.cols / params_.downscale, frame.rows / params_.downscale), 0, 0,
             cv::INTER_AREA);
}

void FlowJunction::compute_flow(FlowJunctionDiagnostics& d) {
  d.flow_width_px = small_.cols;
  d.flow_height_px = small_.rows;
  if (!have_prev_small_) {
    cv::swap(prev_small_, small_);
    have_prev_small_ = true;
    prev_frame_yaw_rad_ = frame_yaw_rad_;
    prev_frame_pitch_rad_ = frame_pitch_rad_;
    return;
  }
  vision::HsReport report;
  flow_ = vision::horn_schunck(prev_small_, small_, params_.hs, &report);
  cv::swap(prev_small_, small_);
  if (params_.derotate_fx_px > 0.0) {
    // Yaw to the left (ψ up) moves the scene to the right in the image (u > 0); pitch nose
    // down (θ up, body y left) moves it up (v < 0). First order, uniform over the image.
    const double f = params_.derotate_fx_px / static_cast<double>(params_.downscale);
    const auto du = static_cast<float>(f * angle_diff_rad(frame_yaw_rad_, prev_frame_yaw_rad_));
    const auto dv = static_cast<float>(-f * (frame_pitch_rad_ - prev_frame_pitch_rad_));
    flow_ -= cv::Scalar(du, dv);
  }
  d.flow_computed = true;
  d.hs_iterations = report.iterations;
  magnitude_ = vision::flow_magnitude(flow_);
  d.mean_flow_px = cv::mean(magnitude_)[0];

  // Seed 002 §3.2, Fig. 4, Table 2: the minimum-sum template on the strip.
  const int w = magnitude_.cols, h = magnitude_.rows;
  const int row_begin = std::clamp(static_cast<int>(std::lround(params_.strip_top_frac * h)), 0, h - 1);
  const int row_end = std::clamp(static_cast<int>(std::lround(params_.strip_bottom_frac * h)), row_begin + 1, h);
  const int tw = std::clamp(static_cast<int>(std::lround(params_.template_width_frac * w)), 1, w);
  const vision::TemplateScan scan = vision::scan_templates(magnitude_, row_begin, row_end, tw, params_.template_step_px);
  d.template_centre_px = scan.best_centre_col;
  d.min_template_sum = scan.sums[static_cast<size_t>(scan.best_index)];
  d.psi_p1_rad = psi_p1_rad(d.template_centre_px, w, params_.table);
  // Seed 002 Table 3: after a turn, the expected value adds ψ_p2.
  d.expected_centre_px = expected_centre_px(scan, tw, params_.template_step_px);
  d.post_turn = post_turn_;
  d.psi_p2_rad = post_turn_ ? psi_p2_rad(d.expected_centre_px, w, params_.table) : 0.0;

  // Seed 002 §3.3, eqs. (24)-(26): statistics of the change of the flow.
  if (have_prev_flow_) {
    d.statistics = vision::junction_statistics(prev_flow_, flow_, params_.gradient);
    d.statistics_valid = true;
    const auto n = static_cast<size_t>(params_.statistics_median);
    hist_l_[static_cast<size_t>(hist_next_)] = d.statistics.magnitude_left;
    hist_r_[static_cast<size_t>(hist_next_)] = d.statistics.magnitude_right;
    hist_next_ = static_cast<int>((static_cast<size_t>(hist_next_) + 1) % n);
    hist_n_ = std::min(hist_n_ + 1, params_.statistics_median);
    d.v_ml_median = median_of(hist_l_, static_cast<size_t>(hist_n_));
    d.v_mr_median = median_of(hist_r_, static_cast<size_t>(hist_n_));
    const JunctionTest t =
        junction_test(d.v_ml_median, d.v_mr_median, params_.junction_threshold, params_.junction_ratio_limit);
    d.ratio = t.ratio;
    d.below_threshold = t.below_threshold;
    d.junction_frame = t.junction;
  }
  cv::swap(prev_flow_, flow_);
  have_prev_flow_ = true;
  prev_frame_yaw_rad_ = frame_yaw_rad_;
  prev_frame_pitch_rad_ = frame_pitch_rad_;
}

void FlowJunction::pause_flow() {
  // Seed 002 §4: no flow while turning; the next flow starts from two fresh frames.
  have_prev_small_ = have_prev_flow_ = false;
  junction_streak_ = 0;
  hist_n_ = hist_next_ = 0;
}

Command FlowJunction::cruise_command(const VehicleView& view) const {
  Command c;
  c.mode = CommandMode::kFly;
  c.hold_altitude = true;
  c.altitude_m = params_.cruise_altitude_m;
  c.forward_speed_mps = params_.cruise_speed_mps;
  // Seed 002 Tables 2-3: ψ_r = ψ + ψ_p1 (+ ψ_p2 after a turn).
  const double base = params_.accumulate_yaw ? view.yaw_rad : leg_yaw_rad_;
  c.yaw_ref_rad = base + diag_.psi_p1_rad + diag_.psi_p2_rad;
  return c;
}

FlowJunction::Output FlowJunction::step(const cv::Mat& frame, const VehicleView& view, const Goal& goal) {
  check_frame(frame);
  FlowJunctionDiagnostics& d = diag_;
  d = FlowJunctionDiagnostics{};
  d.stamp_ns = view.stamp_ns;
  d.yaw_rad = view.yaw_rad;
  const Eigen::Vector2d pos = view.position_m.head<2>();
  frame_yaw_rad_ = view.yaw_rad;
  frame_pitch_rad_ = view.pitch_rad;
  if (!have_leg_) {
    leg_yaw_rad_ = view.yaw_rad;
    have_leg_ = true;
  }
  Command cmd;

  if (state_ == FlowJunctionState::kTurn) {
    d.flow_paused = true;
    const double err = angle_diff_rad(turn_yaw_ref_rad_, view.yaw_rad);
    // Yaw change since the last frame [rad/frame]; the turn is over on the new heading and
    // no longer rotating (< 0.1°/frame, 2.9°/s at 25 Hz).
    const double rate = have_last_yaw_ ? angle_diff_rad(view.yaw_rad, last_yaw_rad_) : 1.0;
    if (std::fabs(err) < params_.turn_done_tolerance_rad && std::fabs(rate) < 0.002) {
      state_ = FlowJunctionState::kCruise;
      post_turn_ = true;
      turn_end_m_ = pos;
      cruise_frames_ = 0;
      disarmed_ = true;
      disarm_from_m_ = pos;
      leg_yaw_rad_ = turn_yaw_ref_rad_;
      pause_flow();
      prepare(frame);
      compute_flow(d);  // keeps this frame as the first of the new flow sequence
      frames_since_flow_ = 0;
      d.flow_paused = false;
    }
    if (state_ == FlowJunctionState::kTurn) {
      cmd.mode = CommandMode::kFly;
      cmd.hold_altitude = true;
      cmd.altitude_m = params_.cruise_altitude_m;
      cmd.forward_speed_mps = 0.0;  // seed 002 §4: the forward velocity is zero in a turn
      cmd.yaw_ref_rad = turn_yaw_ref_rad_;
    } else {
      cmd = cruise_command(view);  // no flow yet: ψ_p1 = ψ_p2 = 0 on the new leg
    }
    held_ = cmd;
    held_diag_ = d;
  } else if (have_prev_small_ && ++frames_since_flow_ < params_.flow_frame_gap) {
    // Between flow frames: the last command holds (seed: one decision per processed frame).
    d = held_diag_;
    d.stamp_ns = view.stamp_ns;
    d.yaw_rad = view.yaw_rad;
    d.flow_computed = false;
    d.junction = false;
    cmd = held_;
  } else {
    frames_since_flow_ = 0;
    prepare(frame);
    compute_flow(d);
    if (d.flow_computed) ++cruise_frames_;
    if (disarmed_ && (pos - disarm_from_m_).norm() >= params_.rearm_distance_m) disarmed_ = false;
    if (post_turn_ && (pos - turn_end_m_).norm() >= params_.post_turn_distance_m) post_turn_ = false;
    d.junction_armed = state_ == FlowJunctionState::kCruise && !disarmed_ && cruise_frames_ > params_.warmup_frames;
    junction_streak_ = d.junction_armed && d.junction_frame ? junction_streak_ + 1 : 0;
    if (junction_streak_ >= params_.junction_confirm_frames) {
      // Seed 002 Table 4: a junction; the action nearest to the goal (§3.3).
      d.junction = true;
      d.decision = choose_action(pos, view.yaw_rad, goal, params_.decision_lookahead_m, params_.turn_angle_rad);
      junction_streak_ = 0;
      disarmed_ = true;
      disarm_from_m_ = pos;
      if (d.decision.action != JunctionAction::kStraight) {
        state_ = FlowJunctionState::kAdvance;
        pending_ = d.decision.action;
        advance_from_m_ = pos;
      }
    }
    cmd = cruise_command(view);
    if (state_ == FlowJunctionState::kAdvance && (pos - advance_from_m_).norm() >= params_.turn_advance_m) {
      state_ = FlowJunctionState::kTurn;
      const double sign = pending_ == JunctionAction::kLeft ? 1.0 : -1.0;
      const double base = params_.accumulate_yaw ? view.yaw_rad : leg_yaw_rad_;
      turn_yaw_ref_rad_ = base + sign * params_.turn_angle_rad;
      pause_flow();
      d.flow_paused = true;
      cmd.forward_speed_mps = 0.0;
      cmd.yaw_ref_rad = turn_yaw_ref_rad_;
    }
    held_ = cmd;
    held_diag_ = d;
  }
  last_yaw_rad_ = view.yaw_rad;
  have_last_yaw_ = true;
  d.state = state_;
  d.yaw_ref_rad = cmd.yaw_ref_rad;
  return {cmd, d};
}

}  // namespace argus::nav
