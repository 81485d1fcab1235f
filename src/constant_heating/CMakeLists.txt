# Constant heating of the gas (a run-time module; registered in src/run/modules.def).
add_library(multizoom_constant_heating constant_heating.cpp)
target_include_directories(multizoom_constant_heating PUBLIC include)
target_link_libraries(multizoom_constant_heating PUBLIC multizoom_module multizoom_config
                      PRIVATE multizoom_warnings)
