# Benchmarks: programs that print a figure beside its baseline measured in the same run.
# Not part of ctest. Run: build/bench/transport_bench
add_executable(transport_bench transport_bench.cpp)
target_link_libraries(transport_bench PRIVATE argus_dds argus_test_support CLI11::CLI11)
argus_warnings(transport_bench)
set_target_properties(transport_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(mcap_write_bench mcap_write_bench.cpp)
target_link_libraries(mcap_write_bench PRIVATE argus_record CLI11::CLI11)
argus_warnings(mcap_write_bench)
set_target_properties(mcap_write_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(flow_bench flow_bench.cpp)
target_link_libraries(flow_bench PRIVATE argus_vision CLI11::CLI11)
argus_warnings(flow_bench)
target_compile_definitions(flow_bench PRIVATE OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")
set_target_properties(flow_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(record_e2e_bench record_e2e_bench.cpp)
target_link_libraries(record_e2e_bench PRIVATE argus_test_support argus_dds CLI11::CLI11)
argus_warnings(record_e2e_bench)
set_target_properties(record_e2e_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(record_e2e_bench argus-record argus-camera)

add_executable(dynamics_bench dynamics_bench.cpp)
target_link_libraries(dynamics_bench PRIVATE dynamics_core CLI11::CLI11)
argus_warnings(dynamics_bench)
set_target_properties(dynamics_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE argus_world opencv_imgproc opencv_imgcodecs CLI11::CLI11)
argus_warnings(render_bench)
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(surveillance_bench surveillance_bench.cpp)
target_link_libraries(surveillance_bench PRIVATE surveillance_core opencv_video opencv_videoio CLI11::CLI11)
argus_warnings(surveillance_bench)
target_compile_definitions(surveillance_bench PRIVATE OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")
set_target_properties(surveillance_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(mission_bench mission_bench.cpp)
target_link_libraries(mission_bench PRIVATE nav_closed_loop argus_test_support CLI11::CLI11)
argus_warnings(mission_bench)
set_target_properties(mission_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(mission_bench argus argus-dynamics argus-camera argus-nav argus-record)

add_executable(gaze_bench gaze_bench.cpp)
target_link_libraries(gaze_bench PRIVATE gaze_closed_loop argus_config argus_test_support CLI11::CLI11)
argus_warnings(gaze_bench)
set_target_properties(gaze_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(gaze_bench argus argus-record argus-gaze argus-surveillance argus-camera argus-dynamics)

# Issue 23: tracker quality (CLEAR-MOT, IDF1) on generated clips, tuned and held-out sets,
# beside MOG2 + a greedy IoU tracker in the same run; also frames/s of both.
add_executable(tracker_quality_bench tracker_quality_bench.cpp)
target_link_libraries(tracker_quality_bench PRIVATE surveillance_eval surveillance_config CLI11::CLI11)
argus_warnings(tracker_quality_bench)
target_compile_definitions(tracker_quality_bench PRIVATE OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data"
  ARGUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tracker_quality_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# The recording reader in C++ beside the Python module (python_reader_bench.py drives both).
add_executable(recording_read_bench recording_read_bench.cpp)
target_link_libraries(recording_read_bench PRIVATE argus_record_reader argus_msgs argus_test_support
  opencv_videoio opencv_imgproc CLI11::CLI11)
argus_warnings(recording_read_bench)
target_compile_definitions(recording_read_bench PRIVATE OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")
set_target_properties(recording_read_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
