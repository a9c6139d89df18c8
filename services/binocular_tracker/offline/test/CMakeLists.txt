# The gaze closed loop against the world's ground truth (issue 9 targets): a few simulated
# seconds each at 320x240, well under 20 s of CPU per test in RelWithDebInfo.
argus_add_gtest(NAME gaze_closed_loop_test
  SOURCES gaze_closed_loop_test.cpp
  LIBS gaze_closed_loop
  LABELS unit)

# The lens calibration of seed 001 §3.2 (sharpness search through the thin lens).
argus_add_gtest(NAME lens_calibration_test
  SOURCES lens_calibration_test.cpp
  LIBS gaze_lens_calibration
  LABELS unit)
