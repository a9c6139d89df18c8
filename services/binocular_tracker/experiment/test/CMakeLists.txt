# The trial generator and the experiment's table (pure): worlds from seeds, verdicts, sheet.
argus_add_gtest(NAME gaze_trials_test
  SOURCES gaze_trials_test.cpp
  LIBS gaze_experiment argus_world
  LABELS unit)
