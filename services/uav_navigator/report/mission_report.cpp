#include "services/uav_navigator/report/mission_report.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/core/format.hpp"

namespace argus::nav::report {
namespace {

using format::fixed;

double horizontal(const Eigen::Vector3d& p, const Goal& g) { return std::hypot(p.x() - g.x_m, p.y() - g.y_m); }

// Colours (BGR) of the phases along the path.
cv::Scalar phase_colour(Phase p) {
  switch (p) {
    case Phase::kTakeOff: return {160, 160, 160};
    case Phase::kNavigate: return {200, 90, 20};   // blue: the strategy flies
    case Phase::kApproach: return {40, 160, 40};   // green: straight to the goal
    case Phase::kLand: return {0, 140, 255};       // orange
    case Phase::kDone: return {0, 140, 255};
    case Phase::kFailed: return {0, 0, 220};
  }
  return {0, 0, 0};
}

const char* phase_label(Phase p) {
  switch (p) {
    case Phase::kTakeOff: return "take-off";
    case Phase::kNavigate: return "navigate (vision)";
    case Phase::kApproach: return "approach (to the goal)";
    case Phase::kLand: return "land";
    case Phase::kDone: return "landed";
    case Phase::kFailed: return "failed";
  }
  return "";
}

}  // namespace

const char* to_string(Result r) {
  switch (r) {
    case Result::kReached: return "reached";
    case Result::kCollided: return "collided";
    case Result::kTimeout: return "timeout";
  }
  return "timeout";
}

void rebase_times(MissionLog& log) {
  if (log.states.empty()) return;
  const double t0 = log.states.front().t_s;
  for (auto& x : log.states) x.t_s -= t0;
  for (auto& x : log.phases) x.t_s -= t0;
  for (auto& x : log.junctions) x.t_s -= t0;
  for (auto& x : log.events) x.t_s -= t0;
}

MissionSummary summarize(const MissionLog& log, double land_radius_m) {
  MissionSummary s;
  for (size_t i = 1; i < log.states.size(); ++i) {
    s.path_length_m += (log.states[i].position_m - log.states[i - 1].position_m).head<2>().norm();
  }
  if (!log.states.empty()) {
    s.time_s = log.states.back().t_s;
    if (log.goal) s.final_distance_m = horizontal(log.states.back().position_m, *log.goal);
  }
  bool took_off = false;
  for (const auto& e : log.events) {
    if (e.kind == EventKind::kTakeOff) took_off = true;
    if (e.kind == EventKind::kCollision) {
      s.result = Result::kCollided;
      s.time_s = e.t_s;
      s.collision = e.text;
      return s;
    }
    if (e.kind == EventKind::kLanded && took_off && !s.landing_error_m) {
      s.time_s = e.t_s;
      if (log.goal) s.landing_error_m = horizontal(e.position_m, *log.goal);
    }
  }
  for (const auto& st : log.states) {
    if (st.collided) {
      s.result = Result::kCollided;
      s.time_s = st.t_s;
      return s;
    }
  }
  if (s.landing_error_m && *s.landing_error_m <= land_radius_m) s.result = Result::kReached;
  return s;
}

std::string format_summary(const MissionSummary& s, const MissionLog& log) {
  std::ostringstream out;
  out << "result: " << to_string(s.result) << "\n";
  out << "time_s: " << fixed(s.time_s, 1) << "\n";
  out << "path_length_m: " << fixed(s.path_length_m, 1) << "\n";
  if (s.landing_error_m) {
    out << "landing_error_m: " << fixed(*s.landing_error_m) << "\n";
  } else {
    out << "landing_error_m: none (did not land";
    if (s.final_distance_m >= 0) out << "; " << fixed(s.final_distance_m, 1) << " m from the goal at the end";
    out << ")\n";
  }
  if (log.goal) out << "goal_m: (" << fixed(log.goal->x_m, 1) << ", " << fixed(log.goal->y_m, 1) << ")\n";
  if (!log.strategy.empty()) out << "strategy: " << log.strategy << "\n";
  if (!s.collision.empty()) out << "collision: " << s.collision << "\n";
  out << "junction_decisions: " << log.junctions.size() << "\n";
  for (const auto& j : log.junctions) {
    out << "  t " << fixed(j.t_s, 1) << " s at (" << fixed(j.position_m.x(), 1) << ", " << fixed(j.position_m.y(), 1)
        << "): " << j.action << "  (goal distance straight " << fixed(j.distance_straight_m, 1) << " / left "
        << fixed(j.distance_left_m, 1) << " / right " << fixed(j.distance_right_m, 1) << " m; v_mL "
        << fixed(j.v_ml, 3) << ", v_mR " << fixed(j.v_mr, 3) << ")\n";
  }
  return out.str();
}

cv::Mat draw_mission_map(const MissionLog& log, const MissionSummary& summary, const world::World& world,
                         const MapOptions& options) {
  // The area: the path, the goal and a margin, clipped to nothing (the map may extend).
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  const auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& st : log.states) grow(st.position_m.head<2>());
  if (log.goal) grow({log.goal->x_m, log.goal->y_m});
  if (lo.x() > hi.x()) {  // nothing to show: the scene's bounds
    lo = world.bounds_min_m().head<2>();
    hi = world.bounds_max_m().head<2>();
  }
  lo -= Eigen::Vector2d::Constant(options.margin_m);
  hi += Eigen::Vector2d::Constant(options.margin_m);
  const Eigen::Vector2d size = hi - lo;
  const double scale = options.max_side_px / std::max(size.x(), size.y());  // px per metre
  const int legend_h = 70;
  const int w = std::max(320, static_cast<int>(std::ceil(size.x() * scale)));
  const int h = static_cast<int>(std::ceil(size.y() * scale));
  cv::Mat img(h + legend_h, w, CV_8UC3, cv::Scalar(235, 240, 235));  // open ground
  // x east to the right, y north up.
  const auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - lo.x()) * scale)), static_cast<int>(std::lround((hi.y() - y) * scale)));
  };
  for (const auto& g : world.scene().ground) {
    cv::Scalar fill(225, 225, 225);  // sidewalks, paving, concrete
    if (g.material == world::Material::kAsphalt || g.material == world::Material::kRoad) fill = {200, 200, 200};
    if (g.material == world::Material::kParking) fill = {190, 195, 200};
    if (g.material == world::Material::kGrass) fill = {200, 225, 200};
    cv::rectangle(img, px(g.x0_m, g.y1_m), px(g.x1_m, g.y0_m), fill, cv::FILLED);
  }
  for (const auto& b : world.scene().boxes) {
    cv::Scalar fill(120, 120, 120), edge(70, 70, 70);
    if (b.kind == world::Kind::kCar) fill = {150, 130, 110};
    if (b.kind == world::Kind::kWall) fill = {100, 100, 130};
    cv::rectangle(img, px(b.min_m.x(), b.max_m.y()), px(b.max_m.x(), b.min_m.y()), fill, cv::FILLED);
    cv::rectangle(img, px(b.min_m.x(), b.max_m.y()), px(b.max_m.x(), b.min_m.y()), edge, 1);
  }
  // The path, segment by segment in the colour of the phase at its time.
  size_t pi = 0;
  Phase phase = Phase::kTakeOff;
  for (size_t i = 1; i < log.states.size(); ++i) {
    while (pi < log.phases.size() && log.phases[pi].t_s <= log.states[i].t_s) phase = log.phases[pi++].phase;
    cv::line(img, px(log.states[i - 1].position_m.x(), log.states[i - 1].position_m.y()),
             px(log.states[i].position_m.x(), log.states[i].position_m.y()), phase_colour(phase), 3, cv::LINE_AA);
  }
  const auto label = [&](const std::string& text, cv::Point at, const cv::Scalar& colour) {
    cv::putText(img, text, at + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
  };
  if (!log.states.empty()) {
    const auto& s0 = log.states.front().position_m;
    cv::circle(img, px(s0.x(), s0.y()), 6, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    label("start", px(s0.x(), s0.y()) + cv::Point(8, -8), cv::Scalar(0, 0, 0));
  }
  if (log.goal) {
    const cv::Point g = px(log.goal->x_m, log.goal->y_m);
    cv::circle(img, g, std::max(3, static_cast<int>(std::lround(scale))), cv::Scalar(0, 0, 200), 1, cv::LINE_AA);  // 1 m
    cv::drawMarker(img, g, cv::Scalar(0, 0, 200), cv::MARKER_CROSS, 14, 2, cv::LINE_AA);
    label("goal", g + cv::Point(8, 16), cv::Scalar(0, 0, 200));
  }
  for (const auto& j : log.junctions) {
    const cv::Point p = px(j.position_m.x(), j.position_m.y());
    const cv::Scalar c = j.action == "straight" ? cv::Scalar(120, 60, 0) : cv::Scalar(160, 0, 160);
    cv::drawMarker(img, p, c, cv::MARKER_DIAMOND, 14, 2, cv::LINE_AA);
    label(j.action, p + cv::Point(9, 4), c);
  }
  if (summary.result == Result::kCollided && !log.states.empty()) {
    const auto& e = log.states.back().position_m;
    cv::drawMarker(img, px(e.x(), e.y()), cv::Scalar(0, 0, 255), cv::MARKER_TILTED_CROSS, 18, 3, cv::LINE_AA);
  }
  // Legend and summary under the map, on a band of their own.
  cv::rectangle(img, cv::Point(0, h), cv::Point(w, h + legend_h), cv::Scalar(255, 255, 255), cv::FILLED);
  const int y0 = h + 18;
  std::ostringstream head;
  head << "result: " << to_string(summary.result) << "   time " << fixed(summary.time_s, 1) << " s   path "
       << fixed(summary.path_length_m, 1) << " m   landing error "
       << (summary.landing_error_m ? fixed(*summary.landing_error_m) + " m" : std::string("-")) << "   "
       << log.junctions.size() << " junction decisions";
  cv::putText(img, head.str(), cv::Point(8, y0), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  int x = 8;
  for (Phase p : {Phase::kTakeOff, Phase::kNavigate, Phase::kApproach, Phase::kLand}) {
    cv::line(img, cv::Point(x, y0 + 22), cv::Point(x + 24, y0 + 22), phase_colour(p), 3);
    cv::putText(img, phase_label(p), cv::Point(x + 30, y0 + 27), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    x += 40 + 9 * static_cast<int>(std::string(phase_label(p)).size());
  }
  // A 10 m scale bar, then what the marks mean.
  const int bar = static_cast<int>(std::lround(10 * scale));
  cv::line(img, cv::Point(8, y0 + 42), cv::Point(8 + bar, y0 + 42), cv::Scalar(0, 0, 0), 2);
  cv::putText(img, "10 m    diamond: junction decision    circle: 1 m around the goal    north up",
              cv::Point(14 + bar, y0 + 47), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return img;
}

}  // namespace argus::nav::report
