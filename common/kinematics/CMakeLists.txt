# Kinematics: standard Denavit-Hartenberg chains, the differential error model, its stereo
# extension, tolerance sweeps and the cost-tolerance function of seed 000 (first part).
# Pure: no DDS, no files, no clock. argus_kinematics_config maps the config messages
# (common/config/proto/kinematics.proto) to it through the one config loader.
add_library(argus_kinematics STATIC
  dh.cpp
  stereo.cpp
  head.cpp
  tolerance.cpp
  cost.cpp
  analysis.cpp
  pan_tilt_head.cpp)
target_include_directories(argus_kinematics PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(argus_kinematics PUBLIC argus_core Eigen3::Eigen)
argus_warnings(argus_kinematics)

add_library(argus_kinematics_config STATIC head_config.cpp)
target_link_libraries(argus_kinematics_config PUBLIC argus_kinematics argus_config)
argus_warnings(argus_kinematics_config)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
