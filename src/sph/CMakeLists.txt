add_library(multizoom_sph kernel.cpp density.cpp forces.cpp hydro.cpp pair_loops.cpp)
# The pair loops vectorise only with reassociation allowed (sums over the candidate list); no
# finite-math assumptions, so infinities stay meaningful elsewhere in the library.
set_source_files_properties(pair_loops.cpp PROPERTIES COMPILE_OPTIONS
                            "-O3;-fno-math-errno;-fno-trapping-math;-fassociative-math;-fno-signed-zeros;-mprefer-vector-width=512")
target_include_directories(multizoom_sph PUBLIC include)
target_link_libraries(multizoom_sph PUBLIC multizoom_core multizoom_octree multizoom_config PRIVATE multizoom_warnings)
