#include "services/uav_navigator/core/egomotion_sensors/vote.hpp"

#include <cstdlib>
#include <sstream>

#include "common/core/error.hpp"

namespace argus::nav::ego {

std::string_view to_string(Preference p) {
  switch (p) {
    case Preference::kNotAcceptable: return "NA";
    case Preference::kAcceptable: return "AC";
    case Preference::kFavourable: return "FA";
  }
  return "?";
}

std::string_view to_string(Direction d) {
  switch (d) {
    case Direction::kLeft: return "left";
    case Direction::kForwardLeft: return "forward-left";
    case Direction::kForward: return "forward";
    case Direction::kForwardRight: return "forward-right";
    case Direction::kRight: return "right";
  }
  return "?";
}

PreferenceTables seed_preference_tables() {
  constexpr Preference NA = Preference::kNotAcceptable;
  constexpr Preference AC = Preference::kAcceptable;
  constexpr Preference FA = Preference::kFavourable;
  PreferenceTables t;
  // rows[sensor] = {near, medium, far}; columns L, FL, F, FR, R.
  t.rows[0] = {{{NA, AC, FA, AC, AC},    // far left near   (seed 000 Table 3)
                {AC, AC, FA, AC, AC},    // far left medium
                {FA, AC, AC, AC, AC}}};  // far left far
  t.rows[1] = {{{AC, NA, AC, FA, AC},    // left near
                {AC, AC, FA, AC, AC},    // left medium
                {AC, FA, AC, AC, AC}}};  // left far        (seed 000 Table 3)
  t.rows[2] = {{{AC, FA, NA, FA, AC},    // front near
                {AC, AC, AC, AC, AC},    // front medium
                {AC, AC, FA, AC, AC}}};  // front far       (seed 000 Table 3)
  t.rows[3] = {{{AC, FA, AC, NA, AC},    // right near
                {AC, AC, FA, AC, AC},    // right medium    (seed 000 Table 3)
                {AC, AC, AC, FA, AC}}};  // right far
  t.rows[4] = {{{AC, AC, FA, AC, NA},    // far right near  (seed 000 Table 3)
                {AC, AC, FA, AC, AC},    // far right medium
                {AC, AC, AC, AC, FA}}};  // far right far
  return t;
}

void validate(const VoteParams& p) {
  if (!(p.favourable_score > p.acceptable_score && p.acceptable_score > p.not_acceptable_score))
    throw usage_error("vote: need favourable_score > acceptable_score > not_acceptable_score");
  for (const auto& sensor : p.tables.rows)
    for (const auto& row : sensor)
      for (const Preference x : row)
        if (static_cast<int>(x) > 2) throw usage_error("vote.tables: unknown preference value");
}

VoteTable vote(const std::array<DistanceClass, kSensorCount>& classes, const VoteParams& p) {
  VoteTable t;
  t.classes = classes;
  t.allowed.fill(true);
  for (int s = 0; s < kSensorCount; ++s) {
    const auto si = static_cast<std::size_t>(s);
    t.rows[si] = p.tables.row(static_cast<SensorId>(s), classes[si]);
    for (int d = 0; d < kDirectionCount; ++d) {
      const auto di = static_cast<std::size_t>(d);
      switch (t.rows[si][di]) {
        case Preference::kFavourable:
          ++t.favourable[di];
          t.score[di] += p.favourable_score;
          break;
        case Preference::kAcceptable:
          ++t.acceptable[di];
          t.score[di] += p.acceptable_score;
          break;
        case Preference::kNotAcceptable:
          ++t.not_acceptable[di];
          t.score[di] += p.not_acceptable_score;
          if (p.not_acceptable_vetoes) t.allowed[di] = false;
          break;
      }
    }
  }
  return t;
}

Choice choose_direction(const VoteTable& t, Direction goal) {
  Choice c;
  int best = -1;
  int best_score = 0;
  int n_best = 0;
  const int g = static_cast<int>(goal);
  const int fwd = static_cast<int>(Direction::kForward);
  for (int d = 0; d < kDirectionCount; ++d) {
    const auto di = static_cast<std::size_t>(d);
    if (!t.allowed[di]) continue;
    if (best < 0 || t.score[di] > best_score) {
      best = d;
      best_score = t.score[di];
      n_best = 1;
      continue;
    }
    if (t.score[di] < best_score) continue;
    ++n_best;
    // Tie: nearer the goal, then nearer forward; the left one stays (strict <).
    const int db = std::abs(best - g), dd = std::abs(d - g);
    const int fb = std::abs(best - fwd), fd = std::abs(d - fwd);
    if (dd < db || (dd == db && fd < fb)) best = d;
  }
  std::ostringstream why;
  if (best < 0) {
    why << "every direction is vetoed by a not-acceptable preference";
    c.why = why.str();
    return c;
  }
  c.found = true;
  c.direction = static_cast<Direction>(best);
  c.tie = n_best > 1;
  why << to_string(c.direction) << ": score " << best_score << " ("
      << column_summary(t, c.direction) << ")";
  if (c.tie) why << ", tied with " << (n_best - 1) << " other(s), nearest the goal side";
  why << "; scores";
  for (int d = 0; d < kDirectionCount; ++d) {
    const auto di = static_cast<std::size_t>(d);
    why << ' ' << to_string(static_cast<Direction>(d)) << '=' << t.score[di]
        << (t.allowed[di] ? "" : "(vetoed)");
  }
  c.why = why.str();
  return c;
}

std::string column_summary(const VoteTable& t, Direction d) {
  const auto di = static_cast<std::size_t>(d);
  std::ostringstream s;
  bool first = true;
  const auto put = [&](int n, const char* name) {
    if (n == 0) return;
    if (!first) s << ' ';
    s << n << ' ' << name;
    first = false;
  };
  put(t.favourable[di], "FA");
  put(t.acceptable[di], "AC");
  put(t.not_acceptable[di], "NA");
  return s.str();
}

}  // namespace argus::nav::ego
