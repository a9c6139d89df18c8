# argus-play: MCAP -> DDS, byte for byte.
add_library(replay_core STATIC core/playback_clock.cpp core/playback_control.cpp)
target_include_directories(replay_core PUBLIC ${CMAKE_SOURCE_DIR})
argus_warnings(replay_core)

add_library(replay_node STATIC node.cpp)
target_link_libraries(replay_node PUBLIC replay_core argus_app argus_dds argus_record argus_record_reader)
argus_warnings(replay_node)

add_executable(argus-play main.cpp)
target_link_libraries(argus-play PRIVATE replay_node)
argus_warnings(argus-play)
install(TARGETS argus-play RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
