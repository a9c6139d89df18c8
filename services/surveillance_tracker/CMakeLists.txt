# argus-surveillance (seed 001 §2.1): peripheral motion detection, α-β tracks, ground plane,
# critical areas. The node and main.cpp come around core/ (DDS glue, config mapping).

# Pure core: detector, assignment, tracker, zones, the per-frame pipeline. No DDS, no files,
# no clock, no threads.
add_library(surveillance_core STATIC
  core/params.cpp
  core/assignment.cpp
  core/detector.cpp
  core/tracker.cpp
  core/zones.cpp
  core/surveillance.cpp)
target_include_directories(surveillance_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(surveillance_core PUBLIC argus_vision argus_estimation argus_core Eigen3::Eigen ${OpenCV_LIBS})
argus_warnings(surveillance_core)
# The fused per-pixel differencing pass is the hot loop: let it vectorise outside debug.
set_source_files_properties(core/detector.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")

# CLEAR MOT metrics against ground truth (tests, the report command). Pure.
add_library(surveillance_mot STATIC core/mot_metrics.cpp)
target_link_libraries(surveillance_mot PUBLIC surveillance_core)
argus_warnings(surveillance_mot)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(core/test)
endif()
