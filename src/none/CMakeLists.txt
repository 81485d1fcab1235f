# The template of a run-time module (not registered: copy it, see include/multizoom/none/module.hpp).
add_library(multizoom_none none.cpp)
target_include_directories(multizoom_none PUBLIC include)
target_link_libraries(multizoom_none PUBLIC multizoom_module multizoom_config PRIVATE multizoom_warnings)
