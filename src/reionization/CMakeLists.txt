# Reionization heating of the cold gas (a run-time module; registered in src/run/modules.def).
add_library(multizoom_reionization reionization.cpp)
target_include_directories(multizoom_reionization PUBLIC include)
target_link_libraries(multizoom_reionization PUBLIC multizoom_module multizoom_config
                      PRIVATE multizoom_cosmology multizoom_warnings)
