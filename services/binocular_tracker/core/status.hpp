#pragma once
// Error values of gaze_core, with the conventions of argus_estimation
// (common/estimation/status.hpp):
//  - Bad *data* (NaN, parallel rays, a zero focal length, an empty image, a depth the lens
//    cannot focus on) is a normal event for a service fed by cameras and a head: every
//    function returns a Status and never throws, crashes or outputs NaN for it. When the
//    status is not kOk the numeric fields of the result keep their documented defaults (0,
//    a zero command) and must not be used.
//  - Bad *parameters* (a negative gain, min > max) are configuration errors: validate() and
//    the constructors taking a Params struct throw argus::Error from argus::usage_error()
//    (common/core/error.hpp), exit code kUsage, naming the struct and the field.

#include <string_view>

namespace argus::gaze {

enum class Status : int {
  kOk = 0,
  kEmptyInput,     ///< an empty image or table
  kTooFewPoints,   ///< fewer samples than the estimator needs (documented per function)
  kSizeMismatch,   ///< paired inputs of different sizes
  kNonFinite,      ///< a NaN or infinite value in the input
  kDegenerate,     ///< the input does not determine the result: parallel or diverging
                   ///< rays, a zero or negative focal length, no measurable disparity, a
                   ///< rank-deficient calibration table, a flat (contrast-free) image
  kOutOfRange,     ///< the answer lies outside the admissible range (a joint limit, the
                   ///< focus range); the result holds the clamped value, documented per use
};

[[nodiscard]] constexpr std::string_view to_string(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kEmptyInput: return "empty input";
    case Status::kTooFewPoints: return "too few points";
    case Status::kSizeMismatch: return "size mismatch";
    case Status::kNonFinite: return "non-finite input";
    case Status::kDegenerate: return "degenerate input";
    case Status::kOutOfRange: return "out of range";
  }
  return "unknown";
}

/// A scalar with its status; `value` is 0 unless status is kOk (kOutOfRange: documented).
struct Scalar {
  Status status = Status::kEmptyInput;
  double value = 0.0;
  [[nodiscard]] bool ok() const { return status == Status::kOk; }
};

}  // namespace argus::gaze
