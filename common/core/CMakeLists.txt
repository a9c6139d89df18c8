# Time, logging, errors, checksums: no DDS, no config, no files.
add_library(argus_core STATIC log.cpp time.cpp checksum.cpp geometry.cpp install_paths.cpp statistics.cpp topic_filter.cpp utf8.cpp)
target_include_directories(argus_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(argus_core PUBLIC Threads::Threads Eigen3::Eigen)
argus_warnings(argus_core)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
