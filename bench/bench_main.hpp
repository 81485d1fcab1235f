#pragma once
// Shared main of the Google Benchmark programs: the allocator set as the multizoom executable sets
// it (core/memory.hpp), then the benchmark library's own argument handling and run.
#include <benchmark/benchmark.h>

#include "multizoom/core/memory.hpp"

namespace bench {

inline int run_benchmarks(int argc, char** argv) {
  multizoom::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bench
