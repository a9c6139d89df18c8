# The one DDS wrapper: participant, typed and raw readers/writers, status heartbeat.
add_library(argus_dds STATIC participant.cpp raw_type.cpp status_publisher.cpp step_reporter.cpp lockstep_gate.cpp lockstep_master.cpp discovery.cpp
  security.cpp match_watch.cpp)
target_link_libraries(argus_dds PUBLIC argus_core argus_msgs fastrtps fastcdr Threads::Threads
  PRIVATE OpenSSL::Crypto)
argus_warnings(argus_dds)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
