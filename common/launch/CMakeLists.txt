# Multi-process deployment on one host: manifests, child processes, output, /dev/shm hygiene.
add_library(argus_launch STATIC
  child_process.cpp shm_files.cpp manifest.cpp output_mux.cpp launcher.cpp)
target_link_libraries(argus_launch PUBLIC argus_app argus_config argus_dds)
argus_warnings(argus_launch)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
