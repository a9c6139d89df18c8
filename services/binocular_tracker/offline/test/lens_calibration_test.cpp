// The lens calibration of seed 001 §3.2 on the simulated eye: the sharpest focus found by the
// Fibonacci search of the Tenengrad is the thin lens' own focus for each board distance, within
// a small part of the depth of field; the eq. (19) fit of those rows focuses the auto-focus where
// the lens is sharp; the procedure is deterministic.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/error.hpp"
#include "services/binocular_tracker/offline/lens_calibration.hpp"

namespace argus::gaze {
namespace {

LensCalibrationParams small() {
  LensCalibrationParams p;
  p.zooms_mm = {12.5, 25.0, 50.0, 75.0};
  p.distances_m = {1.5, 2.0, 3.0, 5.0, 8.0};
  p.order = 3;
  return p;
}

TEST(LensCalibration, FindsTheThinLensFocusAtEveryDistanceAndZoom) {
  const LensCalibration c = calibrate_lens(small());
  ASSERT_EQ(c.rows.size(), 20U);
  EXPECT_EQ(c.renders, 20 * (21 + 2 * 20));
  for (const LensCalibrationRow& r : c.rows) {
    const double truth = 1.0 / r.distance_m;
    // Within a tenth of the half depth of field (1 px circle) at f/1.2.
    EXPECT_LE(std::fabs(r.focus_dioptre - truth), 0.1 * r.half_field_dpt)
        << "zoom " << r.zoom_mm << " mm, distance " << r.distance_m << " m: " << r.focus_dioptre << " dpt";
    EXPECT_GT(r.sharpness, 0.0);
  }
  ASSERT_EQ(c.fit.status, Status::kOk);
  // The auto-focus through the fitted polynomial lands inside the depth of field at the
  // scenario's zoom and aperture (25 mm, f/4) over the depths it tracks at (3-8 m), also
  // between the table's distances and zooms. (At 1-2 m and long zooms the cubic of eq. (19) in
  // metres is not close enough to 1 / focus for their shallow field: argus calibrate lens
  // prints the residual.)
  AutoFocusParams af;
  for (const double zoom : {25.0, 30.0}) {
    for (const double d : {3.0, 4.5, 6.5, 8.0}) {
      const Scalar foc = focus_for_depth(c.fit.polynomial, d, zoom, af);
      ASSERT_TRUE(foc.ok()) << zoom << " mm " << d << " m";
      const world::ThinLens lens{.focal_length_mm = zoom, .f_number = 4.0, .focus_dioptre = foc.value,
                                 .pixel_pitch_mm = 8.8 / 320};
      EXPECT_TRUE(world::in_depth_of_field(lens, 1.0, d)) << zoom << " mm " << d << " m: " << foc.value << " dpt";
    }
  }
}

TEST(LensCalibration, IsDeterministicAndPrintsTheConfigRows) {
  LensCalibrationParams p = small();
  p.zooms_mm = {25.0};
  const LensCalibration a = calibrate_lens(p), b = calibrate_lens(p);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) EXPECT_EQ(a.rows[i].focus_dioptre, b.rows[i].focus_dioptre);
  const std::string text = format_calibration_pbtxt(a);
  EXPECT_NE(text.find("lens {"), std::string::npos);
  EXPECT_NE(text.find("calibration { focus_dioptre: "), std::string::npos);
  EXPECT_NE(text.find("distance_m: 5.000"), std::string::npos);
}

TEST(LensCalibration, RejectsBadParams) {
  LensCalibrationParams p = small();
  p.distances_m.clear();
  EXPECT_THROW((void)calibrate_lens(p), Error);
  p = small();
  p.focus_max_dioptre = p.focus_min_dioptre;
  EXPECT_THROW((void)calibrate_lens(p), Error);
  p = small();
  p.evaluations = 1;
  EXPECT_THROW((void)calibrate_lens(p), Error);
}

}  // namespace
}  // namespace argus::gaze
