argus_add_gtest(NAME surveillance_core_test
  SOURCES
    assignment_test.cpp
    tracker_test.cpp
    zones_test.cpp
    detector_test.cpp
    mot_metrics_test.cpp
    surveillance_test.cpp
  LIBS surveillance_mot
  LABELS unit)

# Scored on the synthetic plaza (world + camera_source's fixed world view) and on the real
# vtest.avi of opencv-doc (skipped when absent).
argus_add_gtest(NAME surveillance_scenario_test
  SOURCES
    plaza_test.cpp
    vtest_test.cpp
  LIBS surveillance_mot camera_source_sources opencv_videoio
  LABELS unit)
target_compile_definitions(surveillance_scenario_test PRIVATE
  OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")
