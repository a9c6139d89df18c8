# argus-gaze (seed 001 §2.2-2.4, §3): the binocular tracker - saccade, fixation, smooth pursuit,
# vergence and depth, lens control, cross-check with the surveillance tracker. The node and
# main.cpp will come around core/ (DDS glue, config mapping).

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
target_link_libraries(gaze_closed_loop PUBLIC gaze_core argus_world)
argus_warnings(gaze_closed_loop)

add_executable(gaze_closed_loop_tool offline/gaze_closed_loop_tool.cpp)
target_link_libraries(gaze_closed_loop_tool PRIVATE gaze_closed_loop)
argus_warnings(gaze_closed_loop_tool)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(offline/test)
endif()
