# pytest suites of the Python module, one ctest entry per file (they run in parallel under -j2).
# Each gets the module's folder on PYTHONPATH and where the build's binaries and the source tree are.
set(python_env "PYTHONPATH=${ARGUS_PYTHON_DIR}" "ARGUS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    "ARGUS_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1")
if(ARGUS_SANITIZE MATCHES "thread")
  # An uninstrumented interpreter under TSan reports its own threads' hand-overs: the module's
  # code is covered by ASan+UBSan instead.
  return()
elseif(ARGUS_SANITIZE MATCHES "address")
  # The interpreter is not instrumented: the ASan runtime has to come first (preloaded), and
  # libstdc++ with it (else ASan's __cxa_throw interceptor finds no real one and the first C++
  # exception aborts the interpreter). Leak checking is off for these tests only: CPython does
  # not free its own objects at exit.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND python_env "LD_PRELOAD=${libasan} ${libstdcxx}" "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=0")
endif()
foreach(suite recording live errors)
  add_test(NAME python_${suite}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
  set_tests_properties(python_${suite} PROPERTIES LABELS "python;integration" ENVIRONMENT "${python_env}")
endforeach()
