# ARGUS_VERSION_STRING: project version plus the git commit the build was configured from.
execute_process(
  COMMAND git describe --always --dirty --abbrev=10
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE ARGUS_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ARGUS_GIT_DESCRIBE)
  set(ARGUS_GIT_DESCRIBE "unknown")
endif()
set(ARGUS_VERSION_STRING "${PROJECT_VERSION} (${ARGUS_GIT_DESCRIBE})")
