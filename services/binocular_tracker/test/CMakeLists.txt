argus_add_gtest(NAME gaze_node_test
  SOURCES config_test.cpp
  LIBS gaze_node dynamics_node
  LABELS unit)
