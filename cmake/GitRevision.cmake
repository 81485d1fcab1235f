# Generates version.hpp with the git revision at build time (re-run on every build so that
# `multizoom --version` names the revision actually compiled).
set(MULTIZOOM_VERSION_IN ${CMAKE_CURRENT_LIST_DIR}/version.hpp.in)
set(MULTIZOOM_VERSION_OUT ${CMAKE_BINARY_DIR}/generated/multizoom/version.hpp)
add_custom_target(multizoom_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DIN=${MULTIZOOM_VERSION_IN}
          -DOUT=${MULTIZOOM_VERSION_OUT} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_LIST_DIR}/WriteVersion.cmake
  BYPRODUCTS ${MULTIZOOM_VERSION_OUT}
  COMMENT "Recording git revision")
add_library(multizoom_version INTERFACE)
target_include_directories(multizoom_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(multizoom_version multizoom_version_header)
