add_executable(multizoom multizoom/main.cpp multizoom/cmd_run.cpp multizoom/cmd_accel.cpp
               multizoom/cmd_ic.cpp multizoom/ic_plummer.cpp multizoom/ic_sod.cpp multizoom/ic_pancake.cpp multizoom/ic_cosmo.cpp
               multizoom/ic_glass.cpp multizoom/ic_sedov.cpp multizoom/ic_evrard.cpp
               multizoom/cmd_info.cpp multizoom/cmd_zoom.cpp multizoom/cmd_docs.cpp)
target_link_libraries(multizoom PRIVATE multizoom_pipeline multizoom_run multizoom_ics multizoom_cosmology multizoom_io
                      multizoom_gravity multizoom_config multizoom_cooling multizoom_core CLI11::CLI11
                      multizoom_warnings)
# The executable sits at the top of the build directory (the interface contract).
set_target_properties(multizoom PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
