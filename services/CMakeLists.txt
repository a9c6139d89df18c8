add_subdirectory(argus)
add_subdirectory(camera_source)
add_subdirectory(image_probe)
add_subdirectory(recorder)
