argus_add_gtest(NAME recorder_test SOURCES recorder_core_test.cpp LIBS recorder_node argus_msgs argus_test_support LABELS unit)
target_compile_definitions(recorder_test PRIVATE ARGUS_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
