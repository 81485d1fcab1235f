#pragma once
/// Process-wide allocator settings for long runs (called once, at the start of main), and the
/// up-front memory check of sizes given in configurations.
#include <cstdint>
#include <string>

namespace multizoom {

/// Memory the system can give this process now (MemAvailable of /proc/meminfo; 0 if unknown).
std::uint64_t available_memory_bytes();

/// Bytes a particle takes in memory (the structure-of-arrays fields of core/particles.hpp).
inline constexpr double kParticleBytes = 162.0;

/// Refuses (InputError naming `key` and `origin`) a request for `particles` particles of
/// `bytes_per_particle` bytes each (about twice kParticleBytes for an IC maker: the particles and
/// the file's buffers) when it exceeds the memory available; does nothing when that is unknown.
void check_memory(double particles, double bytes_per_particle, const std::string& key,
                  const std::string& origin);

/// Keeps freed large blocks in the heap for reuse instead of returning them to the system, so
/// that the arrays each step allocates (trees, per-particle work arrays) are not page-faulted and
/// zeroed by the kernel again at every step. glibc only; elsewhere it does nothing.
void keep_freed_memory();

}  // namespace multizoom
