# Mission phases of seed 002 §4 (take-off, navigate, approach, land), shared by the strategies.
# Pure: no DDS, no clock, no I/O.
add_library(nav_mission STATIC mission.cpp)
target_include_directories(nav_mission PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(nav_mission PUBLIC argus_core Eigen3::Eigen)
argus_warnings(nav_mission)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
