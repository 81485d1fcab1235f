# Benchmarks (Google Benchmark from Debian's libbenchmark-dev). Not tests: run them by hand, see
# bench/README.md.
find_package(benchmark REQUIRED)

add_executable(bench_gravity bench_gravity.cpp)
target_link_libraries(bench_gravity PRIVATE multizoom_gravity multizoom_ics multizoom_core
                      benchmark::benchmark multizoom_warnings)
