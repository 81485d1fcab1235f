#pragma once
/// Morton (Z-order) keys: 21 bits per dimension interleaved into 63 bits. Used to order particles
/// in memory so that neighbours in space are neighbours in memory (the tree of gravity builds on
/// it).
#include <array>
#include <cstdint>
#include <vector>

#include "multizoom/core/particles.hpp"

namespace multizoom {

/// Interleaves the low 21 bits of ix, iy, iz into a 63-bit Morton key (x in the lowest bit).
std::uint64_t morton_encode(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz);

/// Inverse of morton_encode.
std::array<std::uint32_t, 3> morton_decode(std::uint64_t key);

/// Morton key of every particle inside the cube [lo, lo + size)^3 (positions clamped into it).
std::vector<std::uint64_t> morton_keys(const Particles& p, std::array<double, 3> lo, double size);

/// Sorts the particles in place by Morton key within the given cube (stable: equal keys keep their
/// order, so the result is deterministic). Returns the permutation applied (new i = old perm[i]).
std::vector<std::size_t> morton_reorder(Particles& p, std::array<double, 3> lo, double size);

}  // namespace multizoom
