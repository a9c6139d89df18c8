argus_add_gtest(NAME record_test SOURCES mcap_test.cpp LIBS argus_record argus_test_support LABELS unit)
target_compile_definitions(record_test PRIVATE ARGUS_MCAP_CHECK_DIR="${CMAKE_SOURCE_DIR}/tests/mcap_check")
argus_add_gtest(NAME recording_reader_test SOURCES recording_reader_test.cpp LIBS argus_record_reader LABELS unit)
