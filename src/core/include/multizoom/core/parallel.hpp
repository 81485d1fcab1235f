#pragma once
/// Shared OpenMP policy: O(N) loops over fewer elements than this run serially (a parallel region
/// costs microseconds, and far more on an oversubscribed machine), and a sum whose result depends
/// on the thread count only.
#include <omp.h>

#include <cstddef>
#include <vector>

namespace multizoom {

/// Below this many elements an O(N) loop stays serial.
inline constexpr std::ptrdiff_t kParallelThreshold = 8192;

/// Runs f(i) for i in [0, n) (OpenMP, static schedule) and returns the sum of its results: each
/// thread sums its own contiguous block in order, then the blocks are added in thread order, so
/// the result is the same at every run with the same thread count.
template <class F>
double parallel_sum(std::ptrdiff_t n, F&& f) {
  const int nt = n > kParallelThreshold ? omp_get_max_threads() : 1;
  std::vector<double> part(static_cast<std::size_t>(nt), 0.0);
#pragma omp parallel num_threads(nt)
  {
    double mine = 0.0;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) mine += f(i);
    part[static_cast<std::size_t>(omp_get_thread_num())] = mine;
  }
  double s = 0.0;
  for (double v : part) s += v;
  return s;
}

}  // namespace multizoom
