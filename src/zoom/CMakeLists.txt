add_library(multizoom_zoom region.cpp split.cpp gradients.cpp params.cpp recorder.cpp replay.cpp)
target_include_directories(multizoom_zoom PUBLIC include)
target_link_libraries(multizoom_zoom PUBLIC multizoom_core multizoom_config multizoom_io multizoom_octree
                      multizoom_gravity multizoom_sph PRIVATE multizoom_warnings)
