argus_add_gtest(NAME nav_node_test
  SOURCES nav_config_test.cpp
  LIBS nav_node
  LABELS unit)
