# The warm and cold gas phases and the multiphase bookkeeping (a run-time module; registered in
# src/run/modules.def).
add_library(multizoom_phases phases.cpp)
target_include_directories(multizoom_phases PUBLIC include)
target_link_libraries(multizoom_phases PUBLIC multizoom_module multizoom_config
                      PRIVATE multizoom_cooling multizoom_warnings)
