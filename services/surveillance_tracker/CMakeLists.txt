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

# Evaluation on video it was not tuned on (issue 23): generated clips with known tracks on
# real backgrounds, the tuned and held-out sets, the MOG2 + IoU baseline, box scoring. Pure;
# used by tests and tests/bench/tracker_quality_bench.
add_library(surveillance_eval STATIC
  eval/synthetic_video.cpp
  eval/eval_sets.cpp
  eval/mog2_baseline.cpp
  eval/clip_score.cpp)
target_link_libraries(surveillance_eval PUBLIC surveillance_mot opencv_video opencv_videoio opencv_imgcodecs)
argus_warnings(surveillance_eval)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(core/test)
  add_subdirectory(eval/test)
endif()

# The config mapping (proto -> core params, consistency checks): shared by the node and
# `argus report tracks` (which draws the critical areas through the same ground plane). No DDS.
add_library(surveillance_config STATIC config.cpp)
target_include_directories(surveillance_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(surveillance_config PUBLIC surveillance_core argus_config)
argus_warnings(surveillance_config)

# `argus report tracks`: summary, frames with tracks drawn, ground-track plot. No DDS.
add_library(surveillance_report STATIC report/tracks_report.cpp)
target_include_directories(surveillance_report PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(surveillance_report PUBLIC surveillance_core argus_viz)
argus_warnings(surveillance_report)

# Core results <-> idl/surveillance.idl messages (the node writes them, the report reads them).
add_library(surveillance_wire STATIC wire.cpp)
target_include_directories(surveillance_wire PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(surveillance_wire PUBLIC surveillance_core argus_convert argus_msgs)
argus_warnings(surveillance_wire)

# The DDS node and argus-surveillance.
add_library(surveillance_node STATIC node.cpp)
target_include_directories(surveillance_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(surveillance_node PUBLIC surveillance_config surveillance_wire argus_app argus_dds argus_convert argus_msgs)
argus_warnings(surveillance_node)

add_executable(argus-surveillance main.cpp)
target_link_libraries(argus-surveillance PRIVATE surveillance_node)
argus_warnings(argus-surveillance)
install(TARGETS argus-surveillance RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
