# The evaluation clips and their scoring (issue 23). Backgrounds from opencv-doc; the tests
# that need them skip when it is absent.
argus_add_gtest(NAME surveillance_eval_test
  SOURCES
    synthetic_video_test.cpp
    tracker_quality_test.cpp
  LIBS surveillance_eval surveillance_config
  LABELS unit)
target_compile_definitions(surveillance_eval_test PRIVATE
  OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data"
  ARGUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
