#pragma once
/// Shared OpenMP policy: O(N) loops over fewer elements than this run serially (a parallel region
/// costs microseconds, and far more on an oversubscribed machine).
#include <cstddef>

namespace multizoom {

/// Below this many elements an O(N) loop stays serial.
inline constexpr std::ptrdiff_t kParallelThreshold = 8192;

}  // namespace multizoom
