#pragma once
// Private: the gas particles of a Particles set and their octree, as the density and force loops
// both need them (indices, Morton-ordered tree over the gas, root cube = the periodic box when
// every axis is periodic, else the bounding cube).
#include <algorithm>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"

namespace multizoom::sph {

struct GasTree {
  std::vector<std::size_t> gas;  // indices of the gas particles in p
  Octree tree;                   // over the gas; tree.index[j] indexes `gas`

  GasTree(const Particles& p, const Periodicity& per) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == static_cast<std::uint8_t>(Species::Gas)) gas.push_back(i);
    if (gas.empty()) return;
    std::vector<double> x(gas.size()), y(gas.size()), z(gas.size()), m(gas.size());
    for (std::size_t k = 0; k < gas.size(); ++k) {
      x[k] = p.x[gas[k]];
      y[k] = p.y[gas[k]];
      z[k] = p.z[gas[k]];
      m[k] = p.mass[gas[k]];
    }
    std::array<double, 3> lo{};
    double size = 0;
    if (fully_periodic(per)) {
      size = std::max({per.box[0], per.box[1], per.box[2]});
    } else {
      bounding_cube(x.data(), y.data(), z.data(), gas.size(), lo, size);
    }
    build_octree(tree, x.data(), y.data(), z.data(), m.data(), gas.size(), lo, size, 16);
  }

  static bool fully_periodic(const Periodicity& per) {
    return per.box[0] > 0 && per.box[1] > 0 && per.box[2] > 0;
  }
};

}  // namespace multizoom::sph
