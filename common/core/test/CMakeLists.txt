argus_add_gtest(NAME core_test SOURCES core_test.cpp LIBS argus_core LABELS unit)
