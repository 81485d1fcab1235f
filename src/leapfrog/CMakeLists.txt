add_library(multizoom_leapfrog run_config.cpp run.cpp timeline.cpp progress.cpp stepping.cpp zoom_driver.cpp)
target_include_directories(multizoom_leapfrog PUBLIC include)
target_link_libraries(multizoom_leapfrog PUBLIC multizoom_core multizoom_config multizoom_gravity multizoom_sph multizoom_cosmology multizoom_zoom
                      multizoom_io PRIVATE multizoom_octree multizoom_warnings)
