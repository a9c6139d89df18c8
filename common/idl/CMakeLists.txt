# The IDL type model parsed from the installed .idl files, CDR <-> JSON.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)  # the YAML flow form of samples typed by people (topic pub)
add_library(argus_idl STATIC idl_parser.cpp cdr_json.cpp cdr_encode.cpp leading_stamp.cpp)
target_link_libraries(argus_idl PUBLIC argus_core nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
argus_warnings(argus_idl)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
