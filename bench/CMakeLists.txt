# Benchmarks (Google Benchmark from Debian's libbenchmark-dev). Not tests: run them by hand, see
# bench/README.md.
find_package(benchmark REQUIRED)

add_executable(bench_gravity bench_gravity.cpp)
target_link_libraries(bench_gravity PRIVATE multizoom_gravity multizoom_ics multizoom_core
                      benchmark::benchmark multizoom_warnings)

# Tree gravity (bench/README.md). bench_tree and tree_memory use the private headers of
# src/gravity (kernels.hpp); the library holds their code. tree_memory uses src/octree.
set(MULTIZOOM_BENCH_DATA ${CMAKE_SOURCE_DIR}/../shared/data CACHE PATH
    "Reference data for the tree benchmarks (shared/data); tests/data of the repository first")
foreach(b bench_tree accuracy_table gadget_box_compare tree_memory)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE multizoom_gravity multizoom_io multizoom_ics multizoom_core
                        multizoom_warnings)
  target_compile_definitions(${b} PRIVATE MULTIZOOM_BENCH_REPO="${CMAKE_SOURCE_DIR}"
                             MULTIZOOM_BENCH_DATA="${MULTIZOOM_BENCH_DATA}")
endforeach()
target_link_libraries(bench_tree PRIVATE benchmark::benchmark)
target_include_directories(bench_tree PRIVATE ${CMAKE_SOURCE_DIR}/src/gravity)
target_link_libraries(tree_memory PRIVATE multizoom_octree)
target_include_directories(accuracy_table PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(accuracy_table PRIVATE ${HDF5_C_LIBRARIES})
target_compile_definitions(accuracy_table PRIVATE ${HDF5_DEFINITIONS})

# SPH (bench/README.md): bench_sph (Google Benchmark) and sph_memory, on the jittered lattice of
# sph_common.hpp.
foreach(b bench_sph sph_memory)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE multizoom_sph multizoom_ics multizoom_core multizoom_warnings)
endforeach()
target_link_libraries(bench_sph PRIVATE benchmark::benchmark)
target_include_directories(bench_sph PRIVATE ${CMAKE_SOURCE_DIR}/src/sph)  # neighbour_groups.hpp
target_include_directories(sph_memory PRIVATE ${CMAKE_SOURCE_DIR}/src/sph)  # gas_tree.hpp

# Multiphase (bench/README.md): cooling against an SPH step, the cold density and sticky collisions.
add_executable(bench_multiphase bench_multiphase.cpp)
target_link_libraries(bench_multiphase PRIVATE multizoom_cooling multizoom_sticky multizoom_sph
                      multizoom_ics multizoom_core benchmark::benchmark multizoom_warnings)
target_include_directories(bench_multiphase PRIVATE ${CMAKE_SOURCE_DIR}/src/sph)
