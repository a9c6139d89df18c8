# seed 000 (Yuan & Mallot) §3-6: the egomotion_sensors navigation strategy of argus-nav.
# Pure: no DDS, no config files, no clock, no threads.
add_library(nav_egomotion_sensors STATIC
  fuzzy.cpp
  clusters.cpp
  sensors.cpp
  vote.cpp
  height_control.cpp
  view_control.cpp
  vehicle_motion.cpp
  strategy.cpp)
target_include_directories(nav_egomotion_sensors PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(nav_egomotion_sensors PUBLIC argus_vision argus_estimation argus_core
  Eigen3::Eigen)
argus_warnings(nav_egomotion_sensors)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
