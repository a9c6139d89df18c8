argus_add_gtest(NAME launch_test SOURCES manifest_test.cpp shm_files_test.cpp child_process_test.cpp
  LIBS argus_launch LABELS unit)
add_dependencies(launch_test argus-camera argus-image-probe)
target_compile_definitions(launch_test PRIVATE ARGUS_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
