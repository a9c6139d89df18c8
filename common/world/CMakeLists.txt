# Synthetic world: scene geometry from WorldConfig (city, plaza, obstacle course), queries
# for collisions and ground truth, a software renderer and the thin lens that defocuses its
# frames. Pure: no DDS, no files, no clock.
add_library(argus_world STATIC
  scene.cpp
  world.cpp
  texture.cpp
  renderer.cpp
  thin_lens.cpp)
target_include_directories(argus_world PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(argus_world SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(argus_world PUBLIC argus_core argus_config_proto Eigen3::Eigen opencv_core opencv_imgproc)
argus_warnings(argus_world)
# The rasteriser's and the defocus' inner loops are the hot path: full optimisation outside debug builds.
set_source_files_properties(renderer.cpp thin_lens.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
# The defocus' per-pixel depth-to-blur loop divides under a select: vectorised only when the
# compiler may evaluate the division for every lane (no code here reads floating-point flags).
set_property(SOURCE thin_lens.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-trapping-math)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
