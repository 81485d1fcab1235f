add_library(multizoom_pipeline pipeline.cpp child_ics.cpp level_config.cpp)
target_include_directories(multizoom_pipeline PUBLIC include)
target_link_libraries(multizoom_pipeline PUBLIC multizoom_run multizoom_zoom multizoom_config
                      multizoom_io multizoom_sph multizoom_core PRIVATE multizoom_warnings)
