# Fuzzing (issue 11). The harness bodies (*_fuzz.cpp) are one small library that the regression
# test replays the committed corpus and crash inputs through, in every build. With ARGUS_FUZZ
# (clang, see deploy/fuzz.sh) each harness is also a libFuzzer executable in <build>/fuzz.
set(ARGUS_FUZZ_HARNESSES mcap_reader_fuzz cdr_decode_fuzz config_loader_fuzz)
set(ARGUS_FUZZ_LIBS argus_record argus_idl argus_config argus_msgs argus_core)

add_library(argus_fuzz_harnesses STATIC harness_util.cpp mcap_reader_fuzz.cpp cdr_decode_fuzz.cpp
  config_loader_fuzz.cpp)
target_link_libraries(argus_fuzz_harnesses PUBLIC ${ARGUS_FUZZ_LIBS})
target_compile_definitions(argus_fuzz_harnesses PRIVATE ARGUS_FUZZ_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
argus_warnings(argus_fuzz_harnesses)

argus_add_gtest(NAME fuzz_regression_test SOURCES fuzz_regression_test.cpp
  LIBS argus_fuzz_harnesses LABELS unit)
target_compile_definitions(fuzz_regression_test PRIVATE ARGUS_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(ARGUS_FUZZ)
  foreach(h ${ARGUS_FUZZ_HARNESSES})
    add_executable(${h} ${h}.cpp harness_util.cpp)
    target_link_libraries(${h} PRIVATE ${ARGUS_FUZZ_LIBS})
    target_compile_definitions(${h} PRIVATE ARGUS_FUZZ_ENTRY ARGUS_FUZZ_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
    target_link_options(${h} PRIVATE -fsanitize=fuzzer)
    argus_warnings(${h})
    set_target_properties(${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
  # Writes the seed corpus (small valid inputs) into a folder: fuzz_make_corpus OUT_DIR.
  add_executable(fuzz_make_corpus make_corpus.cpp)
  target_link_libraries(fuzz_make_corpus PRIVATE ${ARGUS_FUZZ_LIBS})
  target_compile_definitions(fuzz_make_corpus PRIVATE ARGUS_FUZZ_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
  argus_warnings(fuzz_make_corpus)
  set_target_properties(fuzz_make_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endif()
