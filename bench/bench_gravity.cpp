// Self-gravity by direct summation (the reference solver) on a Plummer sphere: N = 1024, 4096,
// 16384 with 1 and 2 OpenMP threads. Counters: "pairs/s" (N (N - 1) interactions per evaluation)
// and "particles/s" (targets per second). Wall-clock time is measured (UseRealTime), since the work
// is spread over threads.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdint>

#include "bench_main.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/ics/plummer.hpp"

namespace {

void BM_DirectSelfGravity(benchmark::State& state) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);

  multizoom::ics::PlummerParams ic;
  ic.n = n;
  ic.scale_radius = 0.5890486225480862;  // 3 pi / 16 (Henon units)
  ic.seed = 42;
  multizoom::Particles p = multizoom::ics::make_plummer(ic);

  multizoom::gravity::Params gp;
  gp.G = 1.0;
  gp.softening = 0.02;
  const multizoom::gravity::DirectSummation solver(gp);

  for (auto _ : state) {
    multizoom::gravity::compute_self_gravity(solver, p);
    benchmark::DoNotOptimize(p.ax.data());
    benchmark::ClobberMemory();
  }
  const double nd = static_cast<double>(n);
  const double iters = static_cast<double>(state.iterations());
  state.counters["pairs/s"] =
      benchmark::Counter(nd * (nd - 1.0) * iters, benchmark::Counter::kIsRate);
  state.counters["particles/s"] = benchmark::Counter(nd * iters, benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
}

BENCHMARK(BM_DirectSelfGravity)
    ->ArgNames({"N", "threads"})
    ->ArgsProduct({{1024, 4096, 16384}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return bench::run_benchmarks(argc, argv);
}
