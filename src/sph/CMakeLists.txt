add_library(multizoom_sph kernel.cpp density.cpp forces.cpp hydro.cpp)
target_include_directories(multizoom_sph PUBLIC include)
target_link_libraries(multizoom_sph PUBLIC multizoom_core multizoom_octree multizoom_config PRIVATE multizoom_warnings)
