# The module seam: the interface every run-time module implements, its frame and services. It sits
# below the modules and never includes the run configuration; the registry (src/run) sits above.
add_library(multizoom_module module.cpp neighbours.cpp)
target_include_directories(multizoom_module PUBLIC include)
target_link_libraries(multizoom_module PUBLIC multizoom_core multizoom_octree multizoom_gravity
                      multizoom_sph multizoom_cosmology PRIVATE fmt::fmt multizoom_warnings)
