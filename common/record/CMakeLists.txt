# MCAP recordings: writer, tolerant reader, recovery. No DDS in here.
find_package(ZLIB REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(argus_record STATIC mcap_format.cpp mcap_writer.cpp mcap_reader.cpp bag_info.cpp bag_diff.cpp)
target_link_libraries(argus_record PUBLIC argus_core nlohmann_json::nlohmann_json ZLIB::ZLIB ${ZSTD_LIBRARY} ${LZ4_LIBRARY})
argus_warnings(argus_record)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()

# `argus bag export`: decodes messages (IDL schemas, generated image type) and writes images.
add_library(argus_record_export STATIC bag_export.cpp)
target_link_libraries(argus_record_export PUBLIC argus_record argus_idl argus_convert argus_msgs
  ${OpenCV_LIBS})
argus_warnings(argus_record_export)

# The typed reader: messages of chosen topics in log-time order with their stored IDL types.
add_library(argus_record_reader STATIC recording_reader.cpp bag_edit.cpp)
target_link_libraries(argus_record_reader PUBLIC argus_record argus_idl)
argus_warnings(argus_record_reader)
