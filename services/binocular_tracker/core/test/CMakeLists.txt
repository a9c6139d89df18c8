argus_add_gtest(NAME gaze_core_test
  SOURCES
    gaze_state_test.cpp
    saccade_test.cpp
    vergence_test.cpp
    pursuit_test.cpp
    lens_test.cpp
    fixation_test.cpp
    cross_check_test.cpp
    params_test.cpp
  LIBS gaze_core
  LABELS unit)
