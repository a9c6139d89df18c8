# Integration tests (multi-process, real DDS) and benchmarks. Unit tests live beside their
# libraries under <lib>/test/.
add_subdirectory(support)
add_subdirectory(stand_in)
add_subdirectory(integration)
add_subdirectory(fuzz)
if(ARGUS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
