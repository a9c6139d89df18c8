# argus-record: DDS topics -> MCAP.
add_library(recorder_core STATIC core/snapshot_buffer.cpp)
target_include_directories(recorder_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(recorder_core PUBLIC argus_core argus_idl)
argus_warnings(recorder_core)

add_library(recorder_node STATIC node.cpp)
target_link_libraries(recorder_node PUBLIC recorder_core argus_app argus_dds argus_idl argus_record)
argus_warnings(recorder_node)

add_executable(argus-record main.cpp)
target_link_libraries(argus-record PRIVATE recorder_node)
argus_warnings(argus-record)
install(TARGETS argus-record RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
