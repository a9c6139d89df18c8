# Config schemas (one protobuf message per service) and the one text-format loader.
file(GLOB ARGUS_CONFIG_PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/proto/*.proto)

# Generated protobuf code: its own target, outside the project's warning flags. protoc runs
# at build time into ${ARGUS_GEN_DIR}/argus/config; code includes "camera_source.pb.h".
set(proto_out ${ARGUS_GEN_DIR}/argus/config)
file(MAKE_DIRECTORY ${proto_out})
set(proto_sources)
foreach(proto ${ARGUS_CONFIG_PROTOS})
  get_filename_component(stem ${proto} NAME_WE)
  add_custom_command(
    OUTPUT ${proto_out}/${stem}.pb.cc ${proto_out}/${stem}.pb.h
    COMMAND protobuf::protoc --cpp_out=${proto_out} -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${proto}
    DEPENDS ${ARGUS_CONFIG_PROTOS}
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
  list(APPEND proto_sources ${proto_out}/${stem}.pb.cc)
endforeach()
add_library(argus_config_proto STATIC ${proto_sources})
target_include_directories(argus_config_proto SYSTEM PUBLIC ${proto_out})
target_link_libraries(argus_config_proto PUBLIC protobuf::libprotobuf)
set_target_properties(argus_config_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The proto files are installed beside the IDL: they document every config field.
install(FILES ${ARGUS_CONFIG_PROTOS} DESTINATION share/argus/config)

add_library(argus_config STATIC loader.cpp)
target_link_libraries(argus_config PUBLIC argus_core argus_config_proto)
argus_warnings(argus_config)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
