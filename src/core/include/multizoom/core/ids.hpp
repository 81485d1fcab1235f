#pragma once
/// The one allocator of new particle IDs of a run (zoom inflow children, stars that get new IDs):
/// seeded above every ID present, stored in checkpoints as an integer.
#include <algorithm>
#include <cstdint>

#include "multizoom/core/particles.hpp"

namespace multizoom {

/// Hands out IDs above every ID it has seen.
class IdAllocator {
 public:
  /// The next ID that will be handed out.
  std::uint64_t next() const { return next_; }
  /// Sets the next ID (restart).
  void set_next(std::uint64_t v) { next_ = v; }
  /// Makes every later ID larger than all of p's.
  void reserve_above(const Particles& p) {
    for (std::uint64_t id : p.id) next_ = std::max(next_, id + 1);
  }
  /// The counter itself, for code that takes consecutive IDs (splitting: next_id++).
  std::uint64_t& counter() { return next_; }

 private:
  std::uint64_t next_ = 0;
};

}  // namespace multizoom
