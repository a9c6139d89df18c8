argus_add_gtest(NAME kinematics_test
  SOURCES
    dh_test.cpp
    stereo_test.cpp
    tolerance_test.cpp
    triclops_test.cpp
    pan_tilt_head_test.cpp
  LIBS argus_kinematics argus_kinematics_config
  LABELS unit)
# The TRICLOPS tests read the deploy configs of the source tree.
target_compile_definitions(kinematics_test PRIVATE ARGUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# `argus kinematics tolerance` as a process, on the deploy configs.
argus_add_gtest(NAME kinematics_cli_test
  SOURCES cli_test.cpp
  LIBS argus_core
  LABELS unit)
target_compile_definitions(kinematics_cli_test PRIVATE
  ARGUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ARGUS_BINARY="${CMAKE_BINARY_DIR}/bin/argus")
add_dependencies(kinematics_cli_test argus)
