#pragma once
// Fuzzy encoding of a sensor distance as near / medium / far (seed 000 §6.2: "we encode D in a
// fuzzy way as near, medium and far").
//
// The seed names the three classes but prints no membership functions or breakpoints (the
// OCR text has none, and no figure shows them). We use the usual trapezoidal partition of
// unity (μ_near + μ_medium + μ_far = 1 for every distance):
//
//   μ_near   = 1 up to near_full_m, falling linearly to 0 at medium_full_begin_m
//   μ_medium = rising from near_full_m to 1 at medium_full_begin_m, 1 up to
//              medium_full_end_m, falling to 0 at far_full_m
//   μ_far    = rising from medium_full_end_m to 1 at far_full_m
//
// The encoded class is the one of largest membership; at a crossover (equal memberships)
// the nearer, safer class wins. A distance of +inf (nothing seen) is far.

#include <array>
#include <cstdint>
#include <string_view>

namespace argus::nav::ego {

enum class DistanceClass : uint8_t { kNear = 0, kMedium = 1, kFar = 2 };
inline constexpr int kDistanceClassCount = 3;

[[nodiscard]] std::string_view to_string(DistanceClass c);

/// Breakpoints [m] of the trapezoids, 0 <= near_full < medium_full_begin <= medium_full_end
/// < far_full. Defaults (no seed values, see above): chosen for the seed 002 cruise of 1 m/s,
/// so that "near" (crossover at 4 m) leaves about 4 s to turn away and the walls of a 10 m
/// corridor seen by the outer sensors (about 12 m away) are far.
struct FuzzyParams {
  double near_full_m = 3.0;
  double medium_full_begin_m = 5.0;
  double medium_full_end_m = 8.0;
  double far_full_m = 12.0;
};

struct Membership {
  double near = 0.0;
  double medium = 0.0;
  double far = 0.0;
};

/// Throws argus::Error (usage) unless the breakpoints are finite and ordered as above.
void validate(const FuzzyParams& params, std::string_view name);

/// Memberships of `distance_m` (>= 0; +inf is far). A NaN distance gives near = 1: an
/// unknown value must never look safe.
[[nodiscard]] Membership fuzzify(double distance_m, const FuzzyParams& params);

/// The class of largest membership; ties go to the nearer class.
[[nodiscard]] DistanceClass defuzzify(const Membership& m);

/// defuzzify(fuzzify(distance_m, params)).
[[nodiscard]] DistanceClass classify_distance(double distance_m, const FuzzyParams& params);

}  // namespace argus::nav::ego
