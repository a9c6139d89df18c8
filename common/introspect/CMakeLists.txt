# Looking at a running system: topic list, echo (JSON), hz.
add_library(argus_introspect STATIC rate_meter.cpp topic_tools.cpp)
target_link_libraries(argus_introspect PUBLIC argus_app argus_dds argus_idl)
argus_warnings(argus_introspect)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
