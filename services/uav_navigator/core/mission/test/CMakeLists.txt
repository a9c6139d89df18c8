argus_add_gtest(NAME nav_mission_test
  SOURCES mission_test.cpp
  LIBS nav_mission
  LABELS unit)
