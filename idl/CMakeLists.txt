# The wire contract. One IDL file per domain; every message starts with a Header.
set(ARGUS_IDL_FILES header.idl geometry.idl sensor.idl system.idl vehicle.idl head.idl truth.idl navigation.idl
  surveillance.idl gaze.idl record.idl)
argus_idl_library(NAME argus_msgs FILES ${ARGUS_IDL_FILES})

# The recorder stores each type's IDL text (MCAP schema encoding omgidl): ship the files.
foreach(idl ${ARGUS_IDL_FILES})
  configure_file(${idl} ${ARGUS_SHARE_DIR}/idl/${idl} COPYONLY)
endforeach()
install(FILES ${ARGUS_IDL_FILES} DESTINATION share/argus/idl)
