#include "multizoom/core/morton.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "multizoom/core/parallel.hpp"

namespace multizoom {

namespace {
std::uint64_t spread(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
std::uint32_t compact(std::uint64_t v) {
  v &= 0x1249249249249249ULL;
  v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v ^ (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v ^ (v >> 8)) & 0x1f0000ff0000ffULL;
  v = (v ^ (v >> 16)) & 0x1f00000000ffffULL;
  v = (v ^ (v >> 32)) & 0x1fffffULL;
  return static_cast<std::uint32_t>(v);
}
}  // namespace

std::uint64_t morton_encode(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz) {
  return spread(ix) | spread(iy) << 1 | spread(iz) << 2;
}

std::array<std::uint32_t, 3> morton_decode(std::uint64_t key) {
  return {compact(key), compact(key >> 1), compact(key >> 2)};
}

std::vector<std::uint64_t> morton_keys(const Particles& p, std::array<double, 3> lo, double size) {
  constexpr double kCells = 2097152.0;  // 2^21
  const double scale = kCells / size;
  std::vector<std::uint64_t> keys(p.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  auto cell = [&](double v, double l) {
    const double c = std::floor((v - l) * scale);
    return static_cast<std::uint32_t>(std::clamp(c, 0.0, kCells - 1.0));
  };
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    keys[i] = morton_encode(cell(p.x[i], lo[0]), cell(p.y[i], lo[1]), cell(p.z[i], lo[2]));
  return keys;
}

std::vector<std::size_t> morton_reorder(Particles& p, std::array<double, 3> lo, double size) {
  const auto keys = morton_keys(p, lo, size);
  std::vector<std::size_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  std::stable_sort(perm.begin(), perm.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  p.permute(perm);
  return perm;
}

}  // namespace multizoom
