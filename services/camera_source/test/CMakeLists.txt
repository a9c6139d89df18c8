argus_add_gtest(NAME camera_source_test
  SOURCES moving_texture_test.cpp frame_format_test.cpp sources_test.cpp node_config_test.cpp eye_optics_test.cpp
  LIBS camera_source_node LABELS unit)
target_compile_definitions(camera_source_test PRIVATE
  OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")
