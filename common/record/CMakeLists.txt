# MCAP recordings: writer, tolerant reader, recovery. No DDS in here.
find_package(ZLIB REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
add_library(argus_record STATIC mcap_format.cpp mcap_writer.cpp mcap_reader.cpp)
target_link_libraries(argus_record PUBLIC argus_core ZLIB::ZLIB ${ZSTD_LIBRARY} ${LZ4_LIBRARY})
argus_warnings(argus_record)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
