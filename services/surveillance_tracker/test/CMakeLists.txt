argus_add_gtest(NAME surveillance_node_test
  SOURCES config_test.cpp
  LIBS surveillance_node
  LABELS unit)

argus_add_gtest(NAME surveillance_report_test
  SOURCES tracks_report_test.cpp
  LIBS surveillance_report
  LABELS unit)
