# The `argus` Python module: recordings and live topics from Python (README "Python").
# Built for the system Python (Debian's /usr/bin/python3 with python3-numpy), not whichever
# python3 comes first on PATH: a module only imports into the interpreter it was built for.
set(ARGUS_PYTHON "/usr/bin/python3" CACHE FILEPATH "The Python the argus module is built for")
set(Python3_EXECUTABLE "${ARGUS_PYTHON}" CACHE FILEPATH "" FORCE)
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(ARGUS_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")  # PYTHONPATH for the module
pybind11_add_module(argus_python MODULE argus_module.cpp)
set_target_properties(argus_python PROPERTIES OUTPUT_NAME _argus
                      LIBRARY_OUTPUT_DIRECTORY ${ARGUS_PYTHON_DIR}/argus)
target_link_libraries(argus_python PRIVATE argus_record_reader argus_record argus_introspect)
argus_warnings(argus_python)

# The pure-Python part of the package, beside the compiled module.
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(argus/${f} ${ARGUS_PYTHON_DIR}/argus/${f} COPYONLY)
endforeach()

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
