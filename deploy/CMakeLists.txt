# DDS profiles live in the share folder beside the binaries (build tree and installed tree).
file(GLOB ARGUS_PROFILES ${CMAKE_CURRENT_SOURCE_DIR}/profiles/*.xml)
foreach(p ${ARGUS_PROFILES})
  get_filename_component(name ${p} NAME)
  configure_file(${p} ${ARGUS_SHARE_DIR}/profiles/${name} COPYONLY)
endforeach()

# argus_lan.xml: the default profile with the UDP transport on every interface instead of
# loopback only, for services spread over hosts (README, "More than one host"). Made from
# argus_default.xml so that the QoS of both stay one text.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/profiles/argus_default.xml ARGUS_DEFAULT_PROFILE)
string(REGEX REPLACE "[ ]*<interfaceWhiteList>[^<]*<address>127.0.0.1</address>[^<]*</interfaceWhiteList>\n" ""
  ARGUS_LAN_PROFILE "${ARGUS_DEFAULT_PROFILE}")
if(ARGUS_LAN_PROFILE STREQUAL ARGUS_DEFAULT_PROFILE)
  message(FATAL_ERROR "deploy/CMakeLists.txt: no loopback whitelist found in argus_default.xml to remove")
endif()
string(REPLACE "argus default DDS profile (DESIGN.md §7)"
  "argus LAN DDS profile, GENERATED from argus_default.xml by deploy/CMakeLists.txt (edit that file):\n  the same QoS, with UDP on every interface (multicast discovery, or a discovery server with\n  ROS_DISCOVERY_SERVER=IP:PORT). The loopback-only note below does not apply"
  ARGUS_LAN_PROFILE "${ARGUS_LAN_PROFILE}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/argus_lan.xml "${ARGUS_LAN_PROFILE}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/argus_lan.xml ${ARGUS_SHARE_DIR}/profiles/argus_lan.xml COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/profiles/argus_default.xml)
install(FILES ${ARGUS_PROFILES} ${CMAKE_CURRENT_BINARY_DIR}/argus_lan.xml DESTINATION share/argus/profiles)
install(PROGRAMS security/make_keystore.sh DESTINATION share/argus/security)
