# A uniform external gravitational field (a run-time module; registered in src/run/modules.def).
add_library(multizoom_uniform_field uniform_field.cpp)
target_include_directories(multizoom_uniform_field PUBLIC include)
target_link_libraries(multizoom_uniform_field PUBLIC multizoom_module multizoom_config
                      PRIVATE multizoom_warnings)
