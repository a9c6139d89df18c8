# uav_navigator (argus-nav): vision-only navigation of the seed 002 quadrotor.
#   core/mission            phases of a mission (take-off, navigate, approach, land), shared
#   core/flow_junction      seed 002: Horn-Schunck flow, min-sum template, junctions
#   core/egomotion_sensors  seed 000: LK egomotion, distance sensors, fuzzy vote
#   offline                 the closed loop in one process (renderer + dynamics + strategy),
#                           for tuning and fast tests; the DDS scenario is deploy/uav_mission
add_subdirectory(core/mission)
add_subdirectory(core/flow_junction)
add_subdirectory(core/egomotion_sensors)
add_subdirectory(offline)

# What a recorded mission did: summary and map picture (`argus report mission`). No DDS.
add_library(nav_report STATIC report/mission_report.cpp)
target_include_directories(nav_report PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(nav_report PUBLIC argus_world opencv_imgproc)
argus_warnings(nav_report)

# The DDS node and argus-nav.
add_library(nav_node STATIC node.cpp)
target_include_directories(nav_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(nav_node PUBLIC nav_flow_junction nav_egomotion_sensors nav_mission argus_app argus_dds
  argus_convert argus_config)
argus_warnings(nav_node)

add_executable(argus-nav main.cpp)
target_link_libraries(argus-nav PRIVATE nav_node)
argus_warnings(argus-nav)
install(TARGETS argus-nav RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
