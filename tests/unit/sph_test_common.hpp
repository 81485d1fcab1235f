#pragma once
// Shared by test_sph_forces and test_sph_comoving: a clustered gas set for the force-loop tests.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "multizoom/core/particles.hpp"
#include "multizoom/sph/density.hpp"

namespace sphtest {

/// Half the particles uniform in the unit cube, half in a Gaussian clump (sigma 0.05) at its
/// centre, wrapped into periodic boxes; random velocities (sigma 0.05), masses in [1, 2) and
/// energies in [0.5, 1.5); densities and smoothing lengths from the density loop.
inline multizoom::Particles gas_cloud(std::size_t n, const multizoom::Periodicity& per,
                                      unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 0.05);
  multizoom::Particles p;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::array<double, 3> x{};
    for (int a = 0; a < 3; ++a) {
      x[a] = i % 2 ? u(rng) : 0.5 + g(rng);
      if (per.box[a] > 0) x[a] -= per.box[a] * std::floor(x[a] / per.box[a]);
    }
    p.push_back(0, i + 1, 1.0 + u(rng), x, {g(rng), g(rng), g(rng)});
    p.u.back() = 0.5 + u(rng);
  }
  multizoom::sph::compute_density(p, per, {});
  return p;
}

}  // namespace sphtest
