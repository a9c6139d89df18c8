argus_add_gtest(NAME nav_egomotion_sensors_test
  SOURCES
    decision_test.cpp
    strategy_test.cpp
  LIBS nav_egomotion_sensors argus_world
  LABELS unit)
