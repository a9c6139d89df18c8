# DDS profiles live in the share folder beside the binaries (build tree and installed tree).
file(GLOB ARGUS_PROFILES ${CMAKE_CURRENT_SOURCE_DIR}/profiles/*.xml)
foreach(p ${ARGUS_PROFILES})
  get_filename_component(name ${p} NAME)
  configure_file(${p} ${ARGUS_SHARE_DIR}/profiles/${name} COPYONLY)
endforeach()
install(FILES ${ARGUS_PROFILES} DESTINATION share/argus/profiles)
