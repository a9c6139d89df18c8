# Multi-process tests over real DDS. Each test takes a domain of its own (DomainLease).
argus_add_gtest(NAME camera_integration_test
  SOURCES camera_to_probe_test.cpp service_stop_test.cpp camera_cli_test.cpp flow_cli_test.cpp
  LIBS argus_test_support argus_core argus_vision ${OpenCV_LIBS} LABELS integration)
target_include_directories(camera_integration_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(camera_integration_test PRIVATE
  OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")
# The binaries under test must be built first.
add_dependencies(camera_integration_test argus argus-camera argus-image-probe)

argus_add_gtest(NAME launch_integration_test
  SOURCES launch_test.cpp manifest_test.cpp topic_tools_test.cpp monitor_test.cpp
  LIBS argus_test_support LABELS integration)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(launch_integration_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(launch_integration_test argus argus-camera argus-image-probe)

argus_add_gtest(NAME record_integration_test
  SOURCES record_test.cpp replay_test.cpp lockstep_test.cpp bag_export_test.cpp
  LIBS argus_test_support argus_record argus_record_reader argus_dds argus_msgs ${OpenCV_LIBS} LABELS integration)
target_include_directories(record_integration_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(record_integration_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(record_integration_test argus argus-camera argus-image-probe argus-record argus-play
  argus-test-transform)

argus_add_gtest(NAME simulation_integration_test SOURCES simulation_test.cpp
  LIBS argus_test_support argus_dds argus_msgs argus_convert LABELS integration)
add_dependencies(simulation_integration_test argus argus-dynamics argus-camera argus-record)

argus_add_gtest(NAME uav_mission_integration_test SOURCES uav_mission_test.cpp nav_node_test.cpp
  LIBS argus_test_support argus_dds argus_msgs argus_convert LABELS integration)
add_dependencies(uav_mission_integration_test argus argus-dynamics argus-camera argus-record argus-nav)

argus_add_gtest(NAME surveillance_integration_test SOURCES surveillance_test.cpp
  LIBS argus_test_support argus_dds argus_msgs LABELS integration)
add_dependencies(surveillance_integration_test argus argus-camera argus-surveillance argus-record argus-play)
target_compile_definitions(surveillance_integration_test PRIVATE
  OPENCV_DATA_DIR="/usr/share/doc/opencv-doc/examples/data")

argus_add_gtest(NAME gaze_integration_test SOURCES gaze_test.cpp gaze_node_test.cpp experiment_test.cpp
  calibrate_cli_test.cpp
  LIBS argus_test_support argus_dds argus_msgs argus_config argus_world argus_convert gaze_config LABELS integration)
add_dependencies(gaze_integration_test argus argus-dynamics argus-camera argus-surveillance argus-gaze argus-record)

# DDS Security (issue 11): keystore by deploy/security/make_keystore.sh, scenarios encrypted.
argus_add_gtest(NAME security_integration_test SOURCES security_test.cpp
  LIBS argus_test_support argus_dds argus_msgs ${OpenCV_LIBS} LABELS integration)
target_include_directories(security_integration_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(security_integration_test argus argus-dynamics argus-camera argus-surveillance argus-gaze
  argus-record argus-nav)

# More than one host (issue 11): two network namespaces joined by a veth pair, LAN profile.
# ... and DDS Security across them, the peers named (issue 22).
argus_add_gtest(NAME multi_host_integration_test SOURCES multi_host_test.cpp
  LIBS argus_test_support LABELS integration)
add_dependencies(multi_host_integration_test argus argus-camera argus-surveillance argus-record)

# kill -9 inside the scenarios (issue 11): restart in real time, a clean end in lockstep.
# ... and steps of the wall clock in real time, made by libfaketime (Debian package libfaketime).
argus_add_gtest(NAME fault_integration_test SOURCES fault_test.cpp load_test.cpp clock_step_test.cpp
  LIBS argus_test_support argus_record LABELS integration)
find_file(ARGUS_LIBFAKETIME libfaketimeMT.so.1
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/faketime /usr/lib/faketime NO_DEFAULT_PATH)
target_compile_definitions(fault_integration_test PRIVATE ARGUS_LIBFAKETIME="${ARGUS_LIBFAKETIME}")
add_dependencies(fault_integration_test argus argus-camera argus-surveillance argus-record argus-dynamics argus-nav
  argus-image-probe)
