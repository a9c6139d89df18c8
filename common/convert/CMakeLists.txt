# Conversions between IDL messages and core types (cv::Mat, Eigen), shared by every node.
add_library(argus_convert STATIC image.cpp geometry.cpp)
target_link_libraries(argus_convert PUBLIC argus_core argus_msgs ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(argus_convert SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
argus_warnings(argus_convert)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
