argus_add_gtest(NAME introspect_test SOURCES rate_meter_test.cpp json_fields_test.cpp LIBS argus_introspect LABELS unit)
target_compile_definitions(introspect_test PRIVATE ARGUS_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
