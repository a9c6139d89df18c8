argus_add_gtest(NAME nav_flow_junction_test
  SOURCES flow_junction_test.cpp
  LIBS nav_flow_junction
  LABELS unit)
