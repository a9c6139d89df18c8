# The IDL type model parsed from the installed .idl files, and CDR -> JSON decoding.
find_package(nlohmann_json 3 REQUIRED)
add_library(argus_idl STATIC idl_parser.cpp cdr_json.cpp)
target_link_libraries(argus_idl PUBLIC argus_core nlohmann_json::nlohmann_json)
argus_warnings(argus_idl)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
