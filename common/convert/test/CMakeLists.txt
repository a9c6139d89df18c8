argus_add_gtest(NAME convert_test SOURCES convert_test.cpp LIBS argus_convert LABELS unit)
