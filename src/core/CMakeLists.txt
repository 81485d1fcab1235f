add_library(multizoom_core particles.cpp morton.cpp units.cpp timers.cpp version.cpp memory.cpp
                           output_lock.cpp module_state.cpp)
target_include_directories(multizoom_core PUBLIC include)
target_link_libraries(multizoom_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt PRIVATE multizoom_warnings multizoom_version)
