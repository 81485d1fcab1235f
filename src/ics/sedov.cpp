#include "multizoom/ics/sedov.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/core/memory.hpp"

namespace multizoom::ics {

config::Section sedov_schema() {
  using config::key;
  using config::Kind;
  config::Section s{"sedov", {}};
  s.keys.push_back(
      key("n", Kind::Int, "40", "lattice points per side (n^3 gas particles)", 2, 1000));
  s.keys.push_back(
      key("size", Kind::Double, "1.0", "side of the periodic cube", 0, INFINITY, true));
  s.keys.push_back(key("density", Kind::Double, "1.0", "ambient density", 0, INFINITY, true));
  s.keys.push_back(key("energy", Kind::Double, "1.0", "blast energy E", 0, INFINITY, true));
  s.keys.push_back(key("heated", Kind::Int, "32",
                       "particles nearest the centre sharing E (32: the two innermost shells of "
                       "an even lattice)",
                       1));
  s.keys.push_back(key("u_background", Kind::Double, "1e-6",
                       "specific internal energy of the cold gas", 0, INFINITY, true));
  return s;
}

SedovParams sedov_params(const YAML::Node& sec, const std::string& origin) {
  SedovParams p;
  p.n = sec["n"].as<std::uint64_t>();
  check_memory(static_cast<double>(p.n) * p.n * p.n, 2 * kParticleBytes, "sedov.n", origin);
  p.size = sec["size"].as<double>();
  p.density = sec["density"].as<double>();
  p.energy = sec["energy"].as<double>();
  p.heated = sec["heated"].as<std::uint64_t>();
  p.u_background = sec["u_background"].as<double>();
  if (p.heated > p.n * p.n * p.n)
    throw InputError(
        fmt::format("{}: sedov.heated = {} exceeds the {} particles of the lattice "
                    "(sedov.n = {})",
                    origin, p.heated, p.n * p.n * p.n, p.n));
  return p;
}

Particles make_sedov(const SedovParams& prm) {
  const std::uint64_t n = prm.n;
  const double dx = prm.size / static_cast<double>(n);
  const double m = prm.density * dx * dx * dx;
  const double c = 0.5 * prm.size;
  Particles p;
  std::vector<double> r2;
  for (std::uint64_t i = 0; i < n; ++i)
    for (std::uint64_t j = 0; j < n; ++j)
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::array<double, 3> pos{(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx};
        p.push_back(static_cast<std::uint8_t>(Species::Gas), p.size() + 1, m, pos, {0, 0, 0});
        r2.push_back((pos[0] - c) * (pos[0] - c) + (pos[1] - c) * (pos[1] - c) +
                     (pos[2] - c) * (pos[2] - c));
      }
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return r2[a] < r2[b]; });
  std::fill(p.u.begin(), p.u.end(), prm.u_background);
  const double u_hot = prm.energy / (static_cast<double>(prm.heated) * m);
  for (std::uint64_t h = 0; h < prm.heated && h < order.size(); ++h) p.u[order[h]] = u_hot;
  return p;
}

}  // namespace multizoom::ics
