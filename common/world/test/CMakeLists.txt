argus_add_gtest(NAME world_test
  SOURCES
    scene_test.cpp
    renderer_test.cpp
    thin_lens_test.cpp
  LIBS argus_world argus_config opencv_imgproc opencv_video
  LABELS unit)
