add_library(multizoom_gravity params.cpp direct.cpp ewald.cpp tree.cpp)
target_include_directories(multizoom_gravity PUBLIC include)
target_link_libraries(multizoom_gravity PUBLIC multizoom_core multizoom_config PRIVATE multizoom_octree multizoom_warnings)
target_sources(multizoom_gravity PRIVATE kernels.cpp)
# The interaction kernels only: reciprocal square roots and reassociated sums (see kernels.hpp).
set_source_files_properties(kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math;-O3;-mprefer-vector-width=512")
