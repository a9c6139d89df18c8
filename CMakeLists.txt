# argus: DDS services for foveated surveillance and vision-only UAV navigation.
cmake_minimum_required(VERSION 3.25)
project(argus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent code everywhere: the Python module (python/) links the same static
# libraries the services do.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# All binaries in build/bin, so that a binary finds the DDS profiles and IDL files at
# <bin>/../share/argus in the build tree exactly as in an installed tree.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(ARGUS_GEN_DIR ${CMAKE_BINARY_DIR}/gen)
set(ARGUS_SHARE_DIR ${CMAKE_BINARY_DIR}/share/argus)

option(ARGUS_BUILD_TESTS "Build the unit and integration tests" ON)
option(ARGUS_BUILD_BENCH "Build the benchmarks under tests/bench (not run by ctest)" ON)
option(ARGUS_BUILD_PYTHON "Build the argus Python module (python/, pybind11)" ON)
set(ARGUS_SANITIZE "" CACHE STRING "Sanitizers for all code, e.g. address,undefined")

if(ARGUS_SANITIZE)
  add_compile_options(-fsanitize=${ARGUS_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ARGUS_SANITIZE})
endif()

# libFuzzer harnesses (tests/fuzz, deploy/fuzz.sh): clang only. All code is instrumented for
# coverage (fuzzer-no-link); only the harness executables link libFuzzer's main. Combine with
# ARGUS_SANITIZE=address,undefined; any UB then stops the run like a crash.
option(ARGUS_FUZZ "Build the libFuzzer harnesses under tests/fuzz (clang only)" OFF)
if(ARGUS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ARGUS_FUZZ needs clang (CXX=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  if(ARGUS_SANITIZE)
    add_compile_options(-fno-sanitize-recover=all)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(ArgusWarnings)
include(ArgusIdl)
include(ArgusVersion)
include(ArgusTesting)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Protobuf 3.21 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # DDS Security keystore checks (common/dds/security)

# ThreadSanitizer build: every executable runs OpenCV serially (no TBB workers, whose hand-over
# TSan cannot see); why in tests/sanitizer/opencv_serial.cpp.
if(ARGUS_SANITIZE MATCHES "thread")
  add_library(argus_tsan_opencv_serial OBJECT tests/sanitizer/opencv_serial.cpp)
  target_include_directories(argus_tsan_opencv_serial SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(argus_tsan_opencv_serial PUBLIC opencv_core)
  set(is_exe "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  link_libraries("$<${is_exe}:$<TARGET_OBJECTS:argus_tsan_opencv_serial>>" "$<${is_exe}:opencv_core>")
endif()

if(ARGUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(deploy)
if(ARGUS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ARGUS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
