# argus_idl_library(NAME <target> FILES a.idl b.idl ...)
# Runs fastddsgen at build time on each IDL file into ${ARGUS_GEN_DIR}/argus/msg and builds
# one static library of the generated types, PubSubTypes and TypeObjects. Code includes
# them as "argus/msg/<file>.h" / "argus/msg/<file>PubSubTypes.h". Nothing generated is
# committed (DESIGN.md rule 7).
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(argus_idl_library)
  cmake_parse_arguments(ARG "" "NAME" "FILES" ${ARGN})
  set(out_dir ${ARGUS_GEN_DIR}/argus/msg)
  file(MAKE_DIRECTORY ${out_dir})
  set(all_idl)
  foreach(idl ${ARG_FILES})
    list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  endforeach()
  set(sources)
  foreach(idl ${ARG_FILES})
    get_filename_component(stem ${idl} NAME_WE)
    set(gen
      ${out_dir}/${stem}.cxx ${out_dir}/${stem}.h
      ${out_dir}/${stem}PubSubTypes.cxx ${out_dir}/${stem}PubSubTypes.h
      ${out_dir}/${stem}TypeObject.cxx ${out_dir}/${stem}TypeObject.h)
    add_custom_command(
      OUTPUT ${gen}
      COMMAND ${FASTDDSGEN} -replace -typeobject -cs -I ${CMAKE_CURRENT_SOURCE_DIR}
              -d ${out_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
      # An included IDL changes the generated code of its includers: depend on all files.
      DEPENDS ${all_idl}
      COMMENT "fastddsgen ${idl}"
      VERBATIM)
    list(APPEND sources ${gen})
  endforeach()
  add_library(${ARG_NAME} STATIC ${sources})
  target_include_directories(${ARG_NAME} SYSTEM PUBLIC ${ARGUS_GEN_DIR})
  target_link_libraries(${ARG_NAME} PUBLIC fastrtps fastcdr)
  set_target_properties(${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # The generated *TypeObject.h says `using namespace eprosima::fastrtps::types` before the
    # .cxx includes <fastcdr/Cdr.h>; the operator== templates of TypesBase.h then make Cdr.h's
    # `uint8_t == Endianness` ambiguous for clang in C++20. Cdr.h first avoids it (ARGUS_FUZZ).
    target_compile_options(${ARG_NAME} PRIVATE -include fastcdr/Cdr.h)
  endif()
endfunction()
