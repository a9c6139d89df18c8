# What every service main() shares: the command-line conventions and the stop signal.
add_library(argus_app STATIC service_cli.cpp shutdown.cpp)
target_link_libraries(argus_app PUBLIC argus_core argus_config argus_dds CLI11::CLI11)
target_compile_definitions(argus_app PRIVATE ARGUS_VERSION_STRING="${ARGUS_VERSION_STRING}")
argus_warnings(argus_app)
