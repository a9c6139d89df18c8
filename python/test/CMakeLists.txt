# pytest suites of the Python module, one ctest entry per file (they run in parallel under -j2).
# Each gets the module's folder on PYTHONPATH and where the build's binaries and the source tree are.
foreach(suite recording live errors)
  add_test(NAME python_${suite}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
  set_tests_properties(python_${suite} PROPERTIES
    LABELS "python;integration"
    ENVIRONMENT "PYTHONPATH=${ARGUS_PYTHON_DIR};ARGUS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};ARGUS_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
