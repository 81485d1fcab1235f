#pragma once
// Shared main of the Google Benchmark programs: the allocator set as the multizoom executable sets
// it (core/memory.hpp), then the benchmark library's own argument handling and run.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "multizoom/core/memory.hpp"

namespace bench {

/// The particle numbers of $SPH_N (default 100000; "100000 1000000" for both).
inline std::vector<std::size_t> sizes() {
  std::vector<std::size_t> out;
  const char* env = std::getenv("SPH_N");
  std::istringstream in(env && *env ? env : "100000");
  for (std::size_t v; in >> v;) out.push_back(v);
  return out;
}

/// Sets the counters every particle benchmark reports: items_per_second (n particle updates per
/// iteration), per_core, threads and N.
inline void rates(benchmark::State& state, double n, int threads) {
  const double items = n * static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(items));
  state.counters["per_core"] = benchmark::Counter(items / threads, benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
  state.counters["N"] = n;
}

/// Registers f(state, a...) as benchmark `name`, timed in wall-clock milliseconds.
template <class F, class... A>
void add(const std::string& name, F f, A... a) {
  benchmark::RegisterBenchmark(name.c_str(), [f, a...](benchmark::State& s) { f(s, a...); })
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

inline int run_benchmarks(int argc, char** argv) {
  multizoom::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bench
