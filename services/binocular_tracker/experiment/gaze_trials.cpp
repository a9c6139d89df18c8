#include "services/binocular_tracker/experiment/gaze_trials.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "services/binocular_tracker/offline/gaze_closed_loop.hpp"

namespace argus::gaze::experiment {
namespace {

using format::fixed;

// SplitMix64 (Steele, Lea, Flood 2014): a tiny generator whose output is fixed by its
// definition, so a seed gives the same draws with every compiler and standard library.
class Draws {
 public:
  // The seed goes through the mixer first: a stream started at seed·γ would make seed s + 1's
  // draws seed s's shifted by one (γ is the stream's own step).
  explicit Draws(uint64_t seed) : state_(mix(seed ^ 0x632BE59BD9B4E5ull)) {}
  uint64_t next() { return mix(state_ += 0x9E3779B97F4A7C15ull); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
  uint32_t below(uint32_t n) { return n == 0 ? 0 : static_cast<uint32_t>(next() % n); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

 private:
  static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double rad) {
  return {std::cos(rad) * v.x() - std::sin(rad) * v.y(), std::sin(rad) * v.x() + std::cos(rad) * v.y()};
}

double deg(double d) { return d * std::numbers::pi / 180.0; }

// How far from `p` along unit `dir` the ray stays inside the box (0 when p is outside).
double run_inside(const Eigen::Vector2d& p, const Eigen::Vector2d& dir, const Eigen::Vector2d& lo,
                  const Eigen::Vector2d& hi) {
  double t = 1e9;
  for (int i = 0; i < 2; ++i) {
    if (dir[i] > 1e-9) t = std::min(t, (hi[i] - p[i]) / dir[i]);
    else if (dir[i] < -1e-9) t = std::min(t, (lo[i] - p[i]) / dir[i]);
  }
  return std::max(0.0, t);
}

// A point of the area (shrunk by `margin`) whose distance from the head is in [min, max]:
// rejection sampling (the draws stay deterministic: a fixed number per accepted point is not
// needed, only the same sequence).
Eigen::Vector2d inner_point(Draws& d, const TrialRanges& r, double margin) {
  const Eigen::Vector2d lo = r.area_min_m.array() + margin, hi = r.area_max_m.array() - margin;
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector2d p{d.uniform(lo.x(), hi.x()), d.uniform(lo.y(), hi.y())};
    const double range = (p - r.head_m).norm();
    if (range >= r.min_depth_m && range <= r.max_depth_m) return p;
  }
  throw usage_error("experiment: no point of the critical area is " + fixed(r.min_depth_m, 1) + "-" +
                    fixed(r.max_depth_m, 1) + " m from the head; check the area and the head position");
}

struct Walk {
  std::vector<Eigen::Vector2d> corners;
  double entry_s = 0.0;
};

// The walk of an intruder coming from `side` at `speed`, entering the area `entry_s` after the
// start (less when the walls leave less room), through `inner`, then on until the run ends.
Walk intruder_walk(Draws& d, const TrialRanges& r, Approach side, double speed, double entry_s,
                   const Eigen::Vector2d& inner) {
  const Eigen::Vector2d lo = r.area_min_m, hi = r.area_max_m;
  Eigen::Vector2d entry = Eigen::Vector2d::Zero(), out_dir = Eigen::Vector2d::UnitX();
  const double along = d.uniform(0.15, 0.85);
  switch (side) {
    case Approach::kWest:
    case Approach::kAcross:
      entry = {lo.x(), lo.y() + along * (hi.y() - lo.y())};
      out_dir = {-1.0, 0.0};
      break;
    case Approach::kEast:
      entry = {hi.x(), lo.y() + along * (hi.y() - lo.y())};
      out_dir = {1.0, 0.0};
      break;
    case Approach::kFar:
      entry = {lo.x() + along * (hi.x() - lo.x()), hi.y()};
      out_dir = {0.0, 1.0};
      break;
  }
  if (side == Approach::kAcross && d.chance(0.5)) {  // from the east instead
    entry.x() = hi.x();
    out_dir = {1.0, 0.0};
  }
  out_dir = rotated(out_dir, deg(d.uniform(-35.0, 35.0)));
  const double room = run_inside(entry, out_dir, r.walk_min_m, r.walk_max_m);
  // At least 1.2 m out: a shorter first leg would let the rounded turn start before the edge.
  const double lead = std::min(std::max(speed * entry_s, 1.2), room);
  Walk w;
  w.entry_s = lead / speed;
  const Eigen::Vector2d start = entry + lead * out_dir;
  // Across: straight through to the opposite side; the others turn at their inner point.
  Eigen::Vector2d through = inner;
  if (side == Approach::kAcross) {
    through = {entry.x() < 0.5 * (lo.x() + hi.x()) ? hi.x() : lo.x(), d.uniform(lo.y() + 0.5, hi.y() - 0.5)};
  }
  // The first corner 1 m inside the area: its rounded turn is cut inside, so the walker crosses
  // the edge on the straight approach, at the time drawn.
  const Eigen::Vector2d turn = entry - 1.0 * out_dir;
  Eigen::Vector2d on_dir = (through - turn).normalized();
  if (side != Approach::kAcross) on_dir = rotated(on_dir, deg(d.uniform(-40.0, 40.0)));
  const double on = std::min(speed * r.duration_s, run_inside(through, on_dir, r.walk_min_m, r.walk_max_m));
  w.corners = {start, turn, through};
  if (on > 1.0) w.corners.push_back(through + on * on_dir);
  // Corners closer than a turn's radius would make the rounded path double back.
  std::vector<Eigen::Vector2d> kept{w.corners.front()};
  for (size_t i = 1; i < w.corners.size(); ++i) {
    if ((w.corners[i] - kept.back()).norm() > 1.5 || i + 1 == w.corners.size()) kept.push_back(w.corners[i]);
  }
  w.corners = kept;
  return w;
}

void add_person(config::WorldConfig::Plaza& plaza, uint32_t id, double speed, double phase_s,
                const std::vector<Eigen::Vector2d>& path) {
  auto* p = plaza.add_person();
  p->set_id(id);
  p->set_speed_mps(speed);
  p->set_loop(false);
  p->set_phase_s(phase_s);
  for (const Eigen::Vector2d& q : path) {
    auto* w = p->add_waypoint();
    w->set_x_m(std::round(q.x() * 1000.0) / 1000.0);  // mm: the world file stays readable
    w->set_y_m(std::round(q.y() * 1000.0) / 1000.0);
  }
}

}  // namespace

const char* to_string(Approach a) {
  switch (a) {
    case Approach::kWest: return "west";
    case Approach::kEast: return "east";
    case Approach::kFar: return "far side";
    case Approach::kAcross: return "across";
  }
  return "?";
}

TrialSpec make_trial(const config::WorldConfig& base, const TrialRanges& r, uint64_t seed) {
  if (base.scene() != config::WorldConfig::PLAZA) {
    throw usage_error("experiment gaze: the base world must be a PLAZA scene (deploy/surveillance/world.pbtxt is)");
  }
  if (!(r.min_speed_mps > 0.0) || r.max_speed_mps < r.min_speed_mps || r.max_entry_s < r.min_entry_s) {
    throw usage_error("experiment gaze: speed and entry ranges must be positive and ordered");
  }
  Draws d(seed);
  TrialSpec t;
  t.seed = seed;
  t.world = base;
  t.world.set_seed(seed);
  t.world.set_target_id(kIntruderId);
  auto& plaza = *t.world.mutable_plaza();
  plaza.clear_person();
  plaza.clear_pillar();
  plaza.set_random_people(0);

  t.approach = static_cast<Approach>(d.below(4));
  t.speed_mps = d.uniform(r.min_speed_mps, r.max_speed_mps);
  t.inner_m = inner_point(d, r, 0.7);
  const Walk walk = intruder_walk(d, r, t.approach, t.speed_mps, d.uniform(r.min_entry_s, r.max_entry_s), t.inner_m);
  t.entry_s = walk.entry_s;
  add_person(plaza, kIntruderId, t.speed_mps, 0.0, rounded_path(walk.corners, 0.6));

  // Distractors: straight crossings outside the area grown by 1.5 m, behind it (the fovea's
  // background) or beside it; each somewhere along its walk at t = 0 (a random phase).
  t.others = d.below(r.max_others + 1);
  const Eigen::Vector2d keep_lo = r.area_min_m.array() - 1.5, keep_hi = r.area_max_m.array() + 1.5;
  for (uint32_t i = 0; i < t.others; ++i) {
    std::vector<Eigen::Vector2d> path;
    if (d.chance(0.7) && keep_hi.y() < r.walk_max_m.y()) {
      const double y = d.uniform(keep_hi.y(), r.walk_max_m.y());
      path = {{r.walk_min_m.x(), y}, {r.walk_max_m.x(), y}};
    } else {
      const bool west = d.chance(0.5) && keep_lo.x() > r.walk_min_m.x();
      const double x = west ? d.uniform(r.walk_min_m.x(), keep_lo.x()) : d.uniform(keep_hi.x(), r.walk_max_m.x());
      path = {{x, r.walk_min_m.y()}, {x, r.walk_max_m.y()}};
    }
    if (d.chance(0.5)) std::swap(path[0], path[1]);
    const double speed = d.uniform(0.8, 1.6);
    add_person(plaza, i + 1, speed, d.uniform(0.0, (path[1] - path[0]).norm() / speed), path);
  }

  // A thin pillar between the head and the intruder's point inside the area.
  if (d.chance(r.pillar_probability)) {
    const Eigen::Vector2d at = r.head_m + d.uniform(0.35, 0.7) * (t.inner_m - r.head_m);
    auto* p = plaza.add_pillar();
    p->set_x_m(std::round(at.x() * 1000.0) / 1000.0);
    p->set_y_m(std::round(at.y() * 1000.0) / 1000.0);
    p->set_side_m(0.2);
    t.pillars = 1;
  }

  // A second intruder from another side, entering 3-6 s after the start: the head stays on the first.
  if (d.chance(r.second_intruder_probability)) {
    const Approach side = static_cast<Approach>((static_cast<int>(t.approach) + 1 + d.below(3)) % 4);
    const double speed = d.uniform(r.min_speed_mps, r.max_speed_mps);
    const Walk second = intruder_walk(d, r, side, speed, d.uniform(3.0, 6.0), inner_point(d, r, 0.7));
    add_person(plaza, kSecondIntruderId, speed, 0.0, rounded_path(second.corners, 0.6));
    t.second_intruder = true;
  }

  if (d.chance(r.brightness_change_probability)) {
    t.brightness_change_s = std::round(d.uniform(2.0, 6.0) * 10.0) / 10.0;
    t.brightness_after = std::round(d.uniform(0.6, 1.5) * 100.0) / 100.0;
  }
  return t;
}

std::string describe(const TrialSpec& t) {
  std::ostringstream o;
  o << to_string(t.approach) << ", " << fixed(t.speed_mps, 2) << " m/s, enters at " << fixed(t.entry_s, 1) << " s, "
    << t.others << (t.others == 1 ? " other" : " others");
  if (t.pillars > 0) o << ", pillar";
  if (t.second_intruder) o << ", 2nd intruder";
  if (t.brightness_change_s >= 0) o << ", light x" << fixed(t.brightness_after, 2) << " at " << fixed(t.brightness_change_s, 1) << " s";
  return o.str();
}

TrialVerdict judge(const TrialResult& r) {
  TrialVerdict v;
  if (!r.ran) return v;
  const report::GazeSummary& s = r.summary;
  v.fixated_in_time = s.fixated_s >= 0 && s.fixation_delay_s >= 0 && s.fixation_delay_s <= 0.5;
  // Pursuit on the intruder: the on-target figures, and the match off the intruder in at most
  // 5 % of the checked frames (a head on someone else has no error to speak of).
  const bool on_intruder = s.truth_frames > 0 && 20 * s.off_target_frames <= s.truth_frames;
  v.pursuit_ok = s.fixated_s >= 0 && on_intruder && s.p95_on_target_error_px <= 5.0 && s.max_on_target_error_px <= 10.0;
  v.losses_ok = s.fixated_s >= 0 && s.losses <= 1;
  v.depth_ok = s.fixated_s >= 0 && (s.depth_frames == 0 || s.p95_depth_error <= 0.03);
  v.focus_ok = s.fixated_s >= 0 && in_focus_share(s) >= 0.95;
  return v;
}

double in_focus_share(const report::GazeSummary& s) {
  if (s.focus_frames == 0) return 1.0;
  return static_cast<double>(s.focus_in_field_frames) / static_cast<double>(s.focus_frames);
}

std::map<std::string, double> state_shares(const report::GazeLog& log) {
  std::map<std::string, double> share;
  if (log.frames.empty()) return share;
  for (const report::GazeFrame& f : log.frames) share[f.state] += 1.0;
  for (auto& [state, n] : share) n /= static_cast<double>(log.frames.size());
  return share;
}

double first_saccade_duration_s(const report::GazeLog& log) {
  int64_t cued = -1;
  for (const report::GazeFrame& f : log.frames) {
    if (!f.transitioned) continue;
    if (cued < 0 && f.previous_state == "waiting" && f.state == "saccade") cued = f.stamp_ns;
    if (cued >= 0 && f.previous_state == "saccade") {
      if (f.state == "fixation") return 1e-9 * static_cast<double>(f.stamp_ns - cued);
      cued = -1;  // timed out back to waiting: the next cue starts anew
    }
  }
  return -1.0;
}

namespace {

std::string share_of(const TrialResult& r, const std::string& state) {
  const auto it = r.state_share.find(state);
  return fixed(100.0 * (it == r.state_share.end() ? 0.0 : it->second), 0);
}

std::string or_dash(bool known, double v, int digits) { return known ? fixed(v, digits) : "-"; }

}  // namespace

std::string format_table_markdown(const std::vector<TrialResult>& results) {
  std::ostringstream o;
  o << "| seed | draw | fixation delay (saccade) s | error mean / p95 / max px | off target | losses | depth p95 / max % "
       "| in focus % | waiting / saccade / µsaccade / fixation / pursuit / vergence % | targets |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  size_t fix = 0, pursuit = 0, losses = 0, depth = 0, focus = 0, ran = 0;
  size_t focus_frames = 0, in_field_frames = 0;
  for (const TrialResult& r : results) {
    o << "| " << r.spec.seed << " | " << describe(r.spec) << " | ";
    if (!r.ran) {
      o << "run failed: " << r.failure << " | | | | | | | |\n";
      continue;
    }
    ++ran;
    const report::GazeSummary& s = r.summary;
    const TrialVerdict v = judge(r);
    fix += v.fixated_in_time;
    pursuit += v.pursuit_ok;
    losses += v.losses_ok;
    depth += v.depth_ok;
    focus += v.focus_ok;
    focus_frames += s.focus_frames;
    in_field_frames += s.focus_in_field_frames;
    o << (s.fixation_delay_s >= 0 ? fixed(s.fixation_delay_s, 2) : std::string("not fixated"))
      << (r.first_saccade_s >= 0 ? " (" + fixed(r.first_saccade_s, 2) + ")" : std::string()) << " | "
      << or_dash(s.truth_frames > 0, s.mean_on_target_error_px, 2) << " / "
      << or_dash(s.truth_frames > 0, s.p95_on_target_error_px, 2) << " / "
      << or_dash(s.truth_frames > 0, s.max_on_target_error_px, 2) << " | " << s.off_target_frames << "/"
      << s.truth_frames << " | " << s.losses << " | " << or_dash(s.depth_frames > 0, 100.0 * s.p95_depth_error, 2)
      << " / " << or_dash(s.depth_frames > 0, 100.0 * s.max_depth_error, 2) << " | "
      << or_dash(s.focus_frames > 0, 100.0 * in_focus_share(s), 0) << " | ";
    const auto& states = report::state_names();
    for (size_t i = 0; i < states.size(); ++i) o << (i ? " / " : "") << share_of(r, states[i]);
    o << " | " << (v.fixated_in_time ? "F" : "-") << (v.pursuit_ok ? "P" : "-") << (v.losses_ok ? "L" : "-")
      << (v.depth_ok ? "D" : "-") << (v.focus_ok ? "A" : "-") << " |\n";
  }
  const auto rate = [&](size_t n) {
    return std::to_string(n) + "/" + std::to_string(results.size()) + " (" +
           fixed(results.empty() ? 0.0 : 100.0 * static_cast<double>(n) / static_cast<double>(results.size()), 0) +
           " %)";
  };
  o << "\nTargets (issue 30; each needs >= 95 % of the runs), of " << results.size() << " runs (" << ran
    << " ran):\n"
    << "- F fixated within 0.5 s of the first intrusion: " << rate(fix) << "\n"
    << "- P pursuit on the intruder (off target <= 5 % of the checked frames), error p95 <= 5 px and max <= 10 px: "
    << rate(pursuit) << "\n"
    << "- L at most one loss: " << rate(losses) << "\n"
    << "- D fixated, depth error p95 <= 3 % at 3-8 m: " << rate(depth) << "\n"
    << "- A fixated, the target within the lens' depth of field (" << fixed(report::kFocusCirclePx, 0)
    << " px circle) in >= 95 % of the pursuit frames from " << fixed(report::kFocusSettleS, 0)
    << " s after the fixation: " << rate(focus) << "; of all runs' such frames: "
    << (focus_frames > 0 ? fixed(100.0 * static_cast<double>(in_field_frames) / static_cast<double>(focus_frames), 1) + " %"
                         : std::string("none"))
    << "\n";
  return o.str();
}

std::string format_table_csv(const std::vector<TrialResult>& results) {
  std::ostringstream o;
  o << "seed,approach,speed_mps,entry_s,others,pillars,second_intruder,brightness_change_s,brightness_after,ran,"
       "first_intrusion_s,first_saccade_s,fixated_s,fixation_delay_s,mean_error_px,p95_error_px,max_error_px,truth_frames,"
       "off_target_frames,losses,reacquisitions,depth_frames,mean_depth_error,p95_depth_error,max_depth_error,"
       "focus_frames,focus_in_field_frames,p95_focus_error_dpt,max_focus_error_dpt";
  for (const std::string& st : report::state_names()) o << ",share_" << (st == "micro-saccade" ? "micro_saccade" : st);
  o << ",fixated_in_time,pursuit_ok,losses_ok,depth_ok,focus_ok\n";
  for (const TrialResult& r : results) {
    const TrialSpec& t = r.spec;
    const report::GazeSummary& s = r.summary;
    const TrialVerdict v = judge(r);
    o << t.seed << "," << to_string(t.approach) << "," << fixed(t.speed_mps, 3) << "," << fixed(t.entry_s, 2) << ","
      << t.others << "," << t.pillars << "," << (t.second_intruder ? 1 : 0) << "," << fixed(t.brightness_change_s, 1)
      << "," << fixed(t.brightness_after, 2) << "," << (r.ran ? 1 : 0) << "," << fixed(r.first_intrusion_s, 3) << ","
      << fixed(r.first_saccade_s, 3) << "," << fixed(s.fixated_s, 3) << "," << fixed(s.fixation_delay_s, 3) << "," << fixed(s.mean_on_target_error_px, 3)
      << "," << fixed(s.p95_on_target_error_px, 3) << "," << fixed(s.max_on_target_error_px, 3) << ","
      << s.truth_frames << "," << s.off_target_frames << "," << s.losses << "," << s.reacquisitions << ","
      << s.depth_frames << "," << fixed(s.mean_depth_error, 5) << "," << fixed(s.p95_depth_error, 5) << ","
      << fixed(s.max_depth_error, 5) << "," << s.focus_frames << "," << s.focus_in_field_frames << ","
      << fixed(s.p95_focus_error_dpt, 4) << "," << fixed(s.max_focus_error_dpt, 4);
    for (const std::string& st : report::state_names()) {
      const auto it = r.state_share.find(st);
      o << "," << fixed(it == r.state_share.end() ? 0.0 : it->second, 4);
    }
    o << "," << v.fixated_in_time << "," << v.pursuit_ok << "," << v.losses_ok << "," << v.depth_ok << "," << v.focus_ok
      << "\n";
  }
  return o.str();
}

cv::Mat draw_sheet(const std::vector<TrialResult>& results, const std::vector<cv::Mat>& pictures, int columns,
                   int tile_width_px) {
  if (results.empty()) return {};
  columns = std::max(1, std::min(columns, static_cast<int>(results.size())));
  int tile_h = 0;
  for (const cv::Mat& p : pictures) {
    if (!p.empty()) tile_h = std::max(tile_h, tile_width_px * p.rows / std::max(1, p.cols));
  }
  if (tile_h == 0) tile_h = tile_width_px * 3 / 4;
  constexpr int kCaption = 40;
  const int rows = (static_cast<int>(results.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * (tile_h + kCaption), columns * tile_width_px, CV_8UC3, cv::Scalar::all(255));
  for (size_t i = 0; i < results.size(); ++i) {
    const TrialResult& r = results[i];
    const int x = static_cast<int>(i) % columns * tile_width_px, y = static_cast<int>(i) / columns * (tile_h + kCaption);
    const TrialVerdict v = judge(r);
    const bool all = v.fixated_in_time && v.pursuit_ok && v.losses_ok && v.depth_ok && v.focus_ok;
    const cv::Scalar colour = !r.ran ? cv::Scalar{0, 0, 200} : all ? cv::Scalar{30, 120, 30} : cv::Scalar{0, 90, 210};
    const report::GazeSummary& s = r.summary;
    const std::string line1 = "seed " + std::to_string(r.spec.seed) + ": " + describe(r.spec);
    const std::string line2 =
        !r.ran ? "run failed: " + r.failure
               : (s.fixation_delay_s >= 0 ? "fixated +" + fixed(s.fixation_delay_s, 2) + " s" : std::string("not fixated")) +
                     ", p95 " + fixed(s.p95_on_target_error_px, 1) + " px, max " + fixed(s.max_on_target_error_px, 1) +
                     " px, off " + std::to_string(s.off_target_frames) + ", losses " + std::to_string(s.losses) +
                     ", depth p95 " + fixed(100.0 * s.p95_depth_error, 1) + " %";
    cv::putText(sheet, line1, {x + 4, y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.36, cv::Scalar::all(20), 1, cv::LINE_AA);
    cv::putText(sheet, line2, {x + 4, y + 33}, cv::FONT_HERSHEY_SIMPLEX, 0.36, colour, 1, cv::LINE_AA);
    if (i < pictures.size() && !pictures[i].empty()) {
      cv::Mat scaled;
      const int h = std::min(tile_h, tile_width_px * pictures[i].rows / std::max(1, pictures[i].cols));
      cv::resize(pictures[i], scaled, {tile_width_px, h}, 0, 0, cv::INTER_AREA);
      if (scaled.type() != sheet.type()) cv::cvtColor(scaled, scaled, cv::COLOR_GRAY2BGR);
      scaled.copyTo(sheet(cv::Rect(x, y + kCaption, tile_width_px, h)));
    }
    cv::rectangle(sheet, cv::Rect(x, y, tile_width_px, tile_h + kCaption), colour, 1);
  }
  return sheet;
}

}  // namespace argus::gaze::experiment
