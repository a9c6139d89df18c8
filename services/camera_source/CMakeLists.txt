# argus-camera: video file / image folder / V4L2 device / synthetic scene -> Image + CameraInfo.

# Pure frame logic: synthetic scene, format conversion, intrinsics. No DDS, no files.
add_library(camera_source_core STATIC
  core/moving_texture.cpp core/frame_format.cpp core/intrinsics.cpp core/world_view.cpp
  core/eye_optics.cpp)
target_include_directories(camera_source_core PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(camera_source_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(camera_source_core PUBLIC ${OpenCV_LIBS} argus_core argus_world)
argus_warnings(camera_source_core)

# Back-ends that read frames from the outside world (files, devices) or the synthetic scene.
add_library(camera_source_sources STATIC
  sources/source_spec.cpp sources/video_source.cpp sources/folder_source.cpp
  sources/device_source.cpp sources/synthetic_source.cpp sources/world_source.cpp)
target_link_libraries(camera_source_sources PUBLIC camera_source_core)
argus_warnings(camera_source_sources)

# The DDS node around them.
add_library(camera_source_node STATIC node.cpp)
target_link_libraries(camera_source_node PUBLIC camera_source_sources argus_app argus_convert argus_dds dynamics_core)
argus_warnings(camera_source_node)

add_executable(argus-camera main.cpp)
target_link_libraries(argus-camera PRIVATE camera_source_node)
argus_warnings(argus-camera)
install(TARGETS argus-camera RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
