# The multi-zoom method: region geometry, splitting, the recorder and the replay, and the run-time
# module that drives them (zoom_module.cpp: registered in src/run/modules.def).
add_library(multizoom_zoom region.cpp split.cpp gradients.cpp params.cpp recorder.cpp replay.cpp
            zoom_module.cpp)
target_include_directories(multizoom_zoom PUBLIC include)
target_link_libraries(multizoom_zoom PUBLIC multizoom_core multizoom_config multizoom_io multizoom_octree
                      multizoom_gravity multizoom_sph multizoom_module multizoom_cosmology
                      PRIVATE multizoom_warnings)
