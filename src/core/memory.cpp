#include "multizoom/core/memory.hpp"

#include <cstdlib>  // defines __GLIBC__ where it applies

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

}  // namespace multizoom
