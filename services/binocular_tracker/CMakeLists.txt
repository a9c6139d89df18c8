# argus-gaze (seed 001 §2.2-2.4, §3): the binocular tracker - saccade, fixation, smooth pursuit,
# vergence and depth, lens control, cross-check with the surveillance tracker. main.cpp and
# node.cpp (DDS glue), config.cpp and wire.cpp (mappings) come around core/.

# Pure core: no DDS, no files, no clock, no threads. Reuses the α-β/Kalman filters
# (argus_estimation), the correlation and single-motion flow (argus_vision), the head
# kinematics (argus_kinematics) and the head plant's state and command types (dynamics_core).
add_library(gaze_core STATIC
  core/image_check.cpp
  core/vergence.cpp
  core/saccade.cpp
  core/pursuit.cpp
  core/fixation.cpp
  core/lens.cpp
  core/cross_check.cpp
  core/gaze_state.cpp
  core/params.cpp
  core/gaze_tracker.cpp)
target_include_directories(gaze_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_core PUBLIC argus_vision argus_estimation argus_kinematics dynamics_core
  argus_core Eigen3::Eigen ${OpenCV_LIBS})
argus_warnings(gaze_core)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(core/test)
endif()

# The gaze loop in one process (plaza world + head plant + GazeTracker), no DDS: for the
# closed-loop tests of issue 9 and tuning (gaze_closed_loop_tool, not installed).
add_library(gaze_closed_loop STATIC offline/gaze_closed_loop.cpp)
target_include_directories(gaze_closed_loop PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_closed_loop PUBLIC gaze_core argus_world camera_source_core)
argus_warnings(gaze_closed_loop)

# seed 001 §3.2's lens calibration on the simulated eye (argus calibrate lens).
add_library(gaze_lens_calibration STATIC offline/lens_calibration.cpp)
target_include_directories(gaze_lens_calibration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_lens_calibration PUBLIC gaze_core argus_world camera_source_core)
argus_warnings(gaze_lens_calibration)

add_executable(gaze_closed_loop_tool offline/gaze_closed_loop_tool.cpp)
target_link_libraries(gaze_closed_loop_tool PRIVATE gaze_closed_loop)
argus_warnings(gaze_closed_loop_tool)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(offline/test)
endif()

# The config mapping (proto -> GazeTrackerSetup, consistency checks) and the wire mapping
# (core <-> idl/gaze.idl, head.idl): shared by the node, the report and the tests. No DDS.
add_library(gaze_config STATIC config.cpp)
target_include_directories(gaze_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_config PUBLIC gaze_core argus_config)
argus_warnings(gaze_config)

add_library(gaze_wire STATIC wire.cpp)
target_include_directories(gaze_wire PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_wire PUBLIC gaze_core argus_convert argus_msgs)
argus_warnings(gaze_wire)

# `argus report gaze`: summary and picture of a recorded run, truth from the world. No DDS.
add_library(gaze_report STATIC report/gaze_report.cpp)
target_include_directories(gaze_report PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_report PUBLIC argus_world argus_viz argus_core Eigen3::Eigen ${OpenCV_LIBS})
argus_warnings(gaze_report)

# A recording read into the report's GazeLog (the MCAP reader and the CDR decoding, no DDS).
add_library(gaze_recording STATIC report/gaze_recording.cpp)
target_include_directories(gaze_recording PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_recording PUBLIC gaze_report gaze_wire argus_record argus_convert argus_msgs)
argus_warnings(gaze_recording)

# `argus experiment gaze`: plaza worlds made from seeds, the table and the sheet. Pure.
add_library(gaze_experiment STATIC experiment/gaze_trials.cpp)
target_include_directories(gaze_experiment PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_experiment PUBLIC gaze_report gaze_closed_loop argus_config)
argus_warnings(gaze_experiment)
if(ARGUS_BUILD_TESTS)
  add_subdirectory(experiment/test)
endif()

# The DDS node and argus-gaze.
add_library(gaze_node STATIC node.cpp)
target_include_directories(gaze_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gaze_node PUBLIC gaze_config gaze_wire argus_app argus_dds argus_convert argus_msgs)
argus_warnings(gaze_node)

add_executable(argus-gaze main.cpp)
target_link_libraries(argus-gaze PRIVATE gaze_node)
argus_warnings(argus-gaze)
install(TARGETS argus-gaze RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
