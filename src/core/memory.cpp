#include "multizoom/core/memory.hpp"

#include <fmt/format.h>

#include <cstdlib>  // defines __GLIBC__ where it applies
#include <fstream>
#include <sstream>

#include "multizoom/core/error.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace multizoom {

void keep_freed_memory() {
#if defined(__GLIBC__)
  // Blocks up to 32 MiB (glibc's largest threshold) from the heap rather than mapped apart and
  // unmapped at free, and no trimming of the heap's free top: a step's arrays reuse the previous
  // step's pages. Memory freed is kept until exit; blocks above 32 MiB are still mapped apart.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (!line.starts_with("MemAvailable:")) continue;
    std::istringstream ss(line.substr(13));
    std::uint64_t kib = 0;
    ss >> kib;
    return kib * 1024;
  }
  return 0;
}

void check_memory(double particles, double bytes_per_particle, const std::string& key,
                  const std::string& origin) {
  const double need = particles * bytes_per_particle;
  const double have = static_cast<double>(available_memory_bytes());
  if (have > 0 && need > have)
    throw InputError(fmt::format(
        "{}: {} = {:.4g} particles need about {:.3g} GB of memory, more than the {:.3g} GB "
        "available",
        origin, key, particles, need / 1e9, have / 1e9));
}

}  // namespace multizoom
