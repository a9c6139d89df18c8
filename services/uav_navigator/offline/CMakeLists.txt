# The uav_mission closed loop in one process (renderer + vehicle dynamics + navigator), no DDS:
# for tuning, fast tests and the mission report.
add_library(nav_closed_loop STATIC closed_loop.cpp)
target_include_directories(nav_closed_loop PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(nav_closed_loop PUBLIC nav_flow_junction nav_egomotion_sensors nav_mission camera_source_core dynamics_world)
argus_warnings(nav_closed_loop)

# Tuning tool: runs one mission and prints the per-frame diagnostics as CSV (not installed).
add_executable(nav_closed_loop_tool closed_loop_tool.cpp)
target_link_libraries(nav_closed_loop_tool PRIVATE nav_closed_loop)
argus_warnings(nav_closed_loop_tool)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
