# Radiative cooling: the KWH96 primordial rate set in collisional ionisation equilibrium, the
# Wiersma et al. (2009) CIE table (embedded from data/cooling at build time: no file to find at run
# time), their tabulation with the exact integration, and the cooling module (registered in
# src/run/modules.def).
set(MULTIZOOM_WIERSMA09 ${PROJECT_SOURCE_DIR}/data/cooling/wiersma09_cie.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MULTIZOOM_WIERSMA09})
file(READ ${MULTIZOOM_WIERSMA09} WIERSMA09_TEXT)
configure_file(wiersma09_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/wiersma09_data.cpp @ONLY)
add_library(multizoom_cooling kwh96.cpp table.cpp module.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/wiersma09_data.cpp)
target_include_directories(multizoom_cooling PUBLIC include)
target_link_libraries(multizoom_cooling PUBLIC multizoom_module multizoom_config
                      PRIVATE multizoom_cosmology multizoom_warnings)
