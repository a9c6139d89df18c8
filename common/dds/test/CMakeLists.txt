argus_add_gtest(NAME dds_test SOURCES cdr_test.cpp raw_roundtrip_test.cpp domain_test.cpp lockstep_gate_test.cpp
  secure_discovery_test.cpp match_watch_test.cpp
  LIBS argus_dds argus_test_support LABELS unit)
