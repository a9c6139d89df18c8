# Looking at a running system: topic list, echo (JSON/CSV), hz, pub, info, delay, bw; the monitor.
add_library(argus_introspect STATIC rate_meter.cpp json_fields.cpp topic_tools.cpp topic_pub.cpp topic_info.cpp
  topic_stats.cpp monitor.cpp record_trigger.cpp)
target_link_libraries(argus_introspect PUBLIC argus_app argus_dds argus_idl)
argus_warnings(argus_introspect)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
