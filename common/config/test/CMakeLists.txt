argus_add_gtest(NAME config_test SOURCES loader_test.cpp LIBS argus_config LABELS unit)
