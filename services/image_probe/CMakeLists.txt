# argus-image-probe: prints what arrives on an image topic (demo, tests, debugging).
add_executable(argus-image-probe main.cpp)
target_link_libraries(argus-image-probe PRIVATE argus_app argus_convert argus_dds)
argus_warnings(argus-image-probe)
install(TARGETS argus-image-probe RUNTIME DESTINATION bin)
