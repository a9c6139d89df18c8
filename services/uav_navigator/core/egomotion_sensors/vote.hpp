#pragma once
// Cooperative decision of seed 000 §6.3: every directional sensor gives one preference —
// favourable (FA), acceptable (AC) or not acceptable (NA) — to each of the five motion
// behaviours left, forward-left, forward, forward-right, right; the 25 preferences are added
// per behaviour and the behaviour with the highest preference is the next flying direction.
//
// The rule tables. Seed Tables 1 (front sensor) and 2 (far-left sensor) lost their bodies in
// the OCR; Table 3 survives and fixes five rows:
//     far left  near   : NA AC FA AC AC
//     left      far    : AC FA AC AC AC
//     front     far    : AC AC FA AC AC
//     right     medium : AC AC FA AC AC
//     far right near   : AC AC FA AC NA
// (we re-read the run-together OCR line "near NA AC FA AC ACleft far AC FA ..." as five rows
// of five; the column sums printed below it — 4 AC 1 NA | 4 AC 1 FA | 1 AC 4 FA | 5 AC |
// 1 NA 4 AC — confirm that reading.) The rules we concluded from these rows and the three
// preference definitions of §6.2 (far: favourable, medium: acceptable, near: forbidden):
//   far    : FA for the sensor's own direction, AC for every other   (left far, front far)
//   medium : AC for its own direction; FA for forward (for the four side sensors: forward
//            stays the preferred way), AC elsewhere                  (right medium)
//            the front sensor at medium gives AC everywhere (forward only acceptable)
//   near   : NA for its own direction; FA for the escape direction, AC elsewhere. The outer
//            sensors escape to forward (far left near, far right near); the left/right
//            sensors to the opposite diagonal; the front sensor to both diagonals (a frontal
//            obstacle is passed by turning, the side sensors decide which way).
// All 75 entries are data (PreferenceTables) and can be replaced in the params.
//
// Scores. The seed "adds the preference values" without printing numbers; FA = 2, AC = 1,
// NA = 0 by default, and an NA vetoes its direction (the seed: "flying in this direction
// should be forbidden") unless not_acceptable_vetoes is false. Ties (the seed gives no rule)
// go to the direction nearest the goal, then the one nearest forward, then the left one.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "services/uav_navigator/core/egomotion_sensors/fuzzy.hpp"
#include "services/uav_navigator/core/egomotion_sensors/sensors.hpp"

namespace argus::nav::ego {

enum class Preference : uint8_t { kNotAcceptable = 0, kAcceptable = 1, kFavourable = 2 };
[[nodiscard]] std::string_view to_string(Preference p);  // "NA", "AC", "FA"

/// The five motion behaviours, left to right (seed 000 §6.3).
enum class Direction : uint8_t {
  kLeft = 0,
  kForwardLeft = 1,
  kForward = 2,
  kForwardRight = 3,
  kRight = 4
};
inline constexpr int kDirectionCount = 5;
[[nodiscard]] std::string_view to_string(Direction d);

using PreferenceRow = std::array<Preference, kDirectionCount>;

/// rows[sensor][distance class] = the preferences for the five directions.
struct PreferenceTables {
  std::array<std::array<PreferenceRow, kDistanceClassCount>, kSensorCount> rows{};
  [[nodiscard]] const PreferenceRow& row(SensorId s, DistanceClass c) const {
    return rows[static_cast<std::size_t>(s)][static_cast<std::size_t>(c)];
  }
};

/// The tables concluded from seed 000 Table 3 (see the file comment).
[[nodiscard]] PreferenceTables seed_preference_tables();

struct VoteParams {
  PreferenceTables tables = seed_preference_tables();
  int favourable_score = 2;
  int acceptable_score = 1;
  int not_acceptable_score = 0;
  bool not_acceptable_vetoes = true;
};

/// Throws argus::Error (usage) unless FA > AC > NA.
void validate(const VoteParams& params);

/// Seed 000 Table 3: one row per sensor and the per-direction totals.
struct VoteTable {
  std::array<DistanceClass, kSensorCount> classes{};
  std::array<PreferenceRow, kSensorCount> rows{};
  std::array<int, kDirectionCount> favourable{};      ///< number of FA per direction
  std::array<int, kDirectionCount> acceptable{};      ///< number of AC per direction
  std::array<int, kDirectionCount> not_acceptable{};  ///< number of NA per direction
  std::array<int, kDirectionCount> score{};           ///< Σ of the scores
  std::array<bool, kDirectionCount> allowed{};        ///< false: vetoed by an NA
};

[[nodiscard]] VoteTable vote(const std::array<DistanceClass, kSensorCount>& classes,
                             const VoteParams& params);

struct Choice {
  bool found = false;  ///< false: every direction is vetoed
  Direction direction = Direction::kForward;
  bool tie = false;  ///< several directions had the best score
  std::string why;   ///< one line for a person
};

/// The highest-scoring allowed direction; ties to the one nearest `goal_direction`, then
/// nearest forward, then leftmost.
[[nodiscard]] Choice choose_direction(const VoteTable& table, Direction goal_direction);

/// The counts of one column as in the second last line of seed 000 Table 3, non-zero counts
/// in the order FA, AC, NA: the seed's forward column "1 AC 4 FAs" reads "4 FA 1 AC".
[[nodiscard]] std::string column_summary(const VoteTable& table, Direction d);

}  // namespace argus::nav::ego
