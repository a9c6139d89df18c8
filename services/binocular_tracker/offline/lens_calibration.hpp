#pragma once
// The lens calibration of seed 001 §3.2 on the simulated head: the table of eq. (20) measured
// from images instead of taken from the lens' formula. For every zoom and every distance of a
// textured board facing the eye, the focus setting at which the image is sharpest, found "using
// the Fibonacci maximum search procedure of Tennenrad focus criterion" (lens.hpp: one render
// through the thin lens of services/camera_source/core/eye_optics.hpp per evaluation, the
// Tenengrad of the image's centre; a coarse scan first brackets the maximum); the rows (focus,
// zoom, distance) fitted by eq. (19). The
// auto-focus of §3.3 then inverts that fit (focus_for_depth). What a user does with a new lens:
// the rows go into the gaze config's `lens { calibration { ... } }`.
//
// The aperture is opened wide (the shallowest depth of field, the sharpest maximum), the
// board fills the view at every zoom and distance. Deterministic: no threads, no clock.

#include <string>
#include <vector>

#include "services/binocular_tracker/core/lens.hpp"
#include "services/camera_source/core/eye_optics.hpp"

namespace argus::gaze {

struct LensCalibrationParams {
  /// The eye (320x240 on an 8.8 mm sensor, as deploy/surveillance); defocus is always on.
  camera::EyeOptics eyes{.width_px = 320, .height_px = 240, .sensor_width_mm = 8.8, .reference_f_number = 0.0,
                         .brightness = 1.0, .brightness_change_s = -1.0, .brightness_after = 1.0, .defocus = {}};
  /// The zoom settings [mm] (seed 001 Table 1: 12.5-75 mm) and the board distances [m] of
  /// the table.
  std::vector<double> zooms_mm{12.5, 25.0, 37.5, 50.0, 62.5, 75.0};
  std::vector<double> distances_m{1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.5, 8.0, 10.0};
  /// The focus range searched [dpt] (the plant's axis: [1, ∞] m).
  double focus_min_dioptre = 0.0;
  double focus_max_dioptre = 1.0;
  double f_number = 1.2;
  /// Renders of the coarse scan over the whole range (at most 0.05 dpt apart: at 75 mm and
  /// f/1.2 a blur of 9 px, below the defocus' clip).
  int coarse_samples = 21;
  /// Evaluations (renders) per search, two searches per row, between the neighbours of the
  /// coarse scan's sharpest sample: 20 bracket the focus to 1/8856 of that.
  int evaluations = 20;
  /// Order of the polynomial of eq. (19).
  int order = 3;
  /// The Tenengrad is taken over the centre of the image, this share of each side.
  double centre_fraction = 0.5;
};

/// Throws argus::Error (usage) for params out of range (no zooms or distances, a distance not
/// beyond the lens, a range not min < max, evaluations outside FibonacciSearch's).
void validate(const LensCalibrationParams& params);

struct LensCalibrationRow {
  double zoom_mm = 0.0;
  double distance_m = 0.0;        ///< of the board, along the optical axis
  double focus_dioptre = 0.0;     ///< the sharpest setting found: the middle of the flat top
  double flat_top_dpt = 0.0;      ///< the width of the sharpness' flat top (the two searches' ends)
  double sharpness = 0.0;         ///< its Tenengrad
  /// Half the width of the depth of field at that distance for a 1 px circle [dpt] at the
  /// calibration aperture: how far from the true focus a setting still looks sharp.
  double half_field_dpt = 0.0;
};

struct LensCalibration {
  std::vector<LensCalibrationRow> rows;
  std::vector<LensSample> table;  ///< the rows as eq. (20) samples (focus, zoom, distance)
  int order = 0;                  ///< params.order
  PolynomialFit fit;              ///< eq. (19) of that order over the table
  int renders = 0;                ///< images rendered
};

/// Runs the calibration. Throws argus::Error (usage) for invalid params or a board that
/// cannot be rendered.
[[nodiscard]] LensCalibration calibrate_lens(const LensCalibrationParams& params);

/// The rows in the text format of the gaze config (binocular_tracker.proto `Lens`):
/// `calibration { focus_dioptre: … zoom_mm: … distance_m: … }`, one per line, with a comment
/// line giving the fit's residual.
[[nodiscard]] std::string format_calibration_pbtxt(const LensCalibration& calibration);

}  // namespace argus::gaze
