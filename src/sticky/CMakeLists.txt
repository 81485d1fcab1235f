# Sticky particles: inelastic collisions of the cold gas (a run-time module; registered in
# src/run/modules.def).
add_library(multizoom_sticky sticky.cpp)
target_include_directories(multizoom_sticky PUBLIC include)
target_link_libraries(multizoom_sticky PUBLIC multizoom_module multizoom_config
                      PRIVATE multizoom_warnings)
