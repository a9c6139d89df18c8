# Strategy flow_junction of seed 002 §3.2-3.3: Horn-Schunck flow on the quarter image, the
# min-sum template (Tables 2, 3), junctions by the variance of the flow change (Table 4).
# Pure: no DDS, no clock, no I/O.
add_library(nav_flow_junction STATIC flow_junction.cpp)
target_include_directories(nav_flow_junction PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(nav_flow_junction PUBLIC nav_mission argus_vision opencv_imgproc)
argus_warnings(nav_flow_junction)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
