argus_add_gtest(NAME idl_test SOURCES idl_test.cpp LIBS argus_idl argus_msgs argus_test_support LABELS unit)
target_compile_definitions(idl_test PRIVATE ARGUS_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
argus_add_gtest(NAME cdr_encode_test SOURCES cdr_encode_test.cpp LIBS argus_idl argus_msgs argus_test_support LABELS unit)
target_compile_definitions(cdr_encode_test PRIVATE ARGUS_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
