argus_add_gtest(NAME introspect_test SOURCES rate_meter_test.cpp LIBS argus_introspect LABELS unit)
