# Test support: random DDS domains, child processes, /dev/shm bookkeeping.
add_library(argus_test_support STATIC process.cpp domain.cpp scenario.cpp recording.cpp
  leak_watch.cpp netns.cpp secure_fixture.cpp stand_in.cpp)
target_include_directories(argus_test_support PUBLIC ${CMAKE_SOURCE_DIR})
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(argus_test_support PUBLIC argus_core argus_launch argus_dds argus_record GTest::gtest
  PRIVATE nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(argus_test_support SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(argus_test_support PUBLIC
  ARGUS_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  ARGUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
argus_warnings(argus_test_support)
