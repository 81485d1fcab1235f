#pragma once
// Private: the gas particles of a Particles set plus the ghosts, and one octree over all of them,
// as the density and force loops both need them. Members are numbered 0..n_gas-1 for the gas of
// p (in p's order) and n_gas.. for the ghosts; tree.index[j] is that member number. The root cube
// is the periodic box when every axis is periodic, else the bounding cube.
#include <algorithm>
#include <vector>

#include "multizoom/core/parallel.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"

namespace multizoom::sph {

// Leaf size of the gas tree (32: fewer cells to test per group walk than 16, measured in
// bench/README.md).
inline constexpr int kGasLeafSize = 32;

struct GasTree {
  std::vector<std::size_t> gas;  // indices of the gas particles in p (members 0..n_gas-1)
  std::size_t n_ghost = 0;       // ghosts are members n_gas..n_gas+n_ghost-1, index k - n_gas
  Octree tree;                   // over every member

  GasTree(const Particles& p, const Particles& ghosts, const Periodicity& per) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == static_cast<std::uint8_t>(Species::Gas)) gas.push_back(i);
    if (gas.empty()) return;  // ghosts alone need nothing computed
    n_ghost = ghosts.size();
    const std::size_t n = gas.size() + n_ghost;
    std::vector<double> x(n), y(n), z(n), m(n);
    const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
    for (std::ptrdiff_t ks = 0; ks < sn; ++ks) {
      const std::size_t k = static_cast<std::size_t>(ks);
      const auto [src, i] = member(p, ghosts, k);
      x[k] = src->x[i];
      y[k] = src->y[i];
      z[k] = src->z[i];
      m[k] = src->mass[i];
    }
    std::array<double, 3> lo{};
    double size = 0;
    if (fully_periodic(per)) {
      size = std::max({per.box[0], per.box[1], per.box[2]});
    } else {
      bounding_cube(x.data(), y.data(), z.data(), n, lo, size);
    }
    build_octree(tree, x.data(), y.data(), z.data(), m.data(), n, lo, size, kGasLeafSize);
  }

  std::size_t n_gas() const {
    return gas.size();
  }
  bool is_ghost(std::size_t member_index) const {
    return member_index >= gas.size();
  }

  // The particle set and index of member k.
  std::pair<const Particles*, std::size_t> member(const Particles& p, const Particles& ghosts,
                                                  std::size_t k) const {
    return k < gas.size() ? std::pair{&p, gas[k]} : std::pair{&ghosts, k - gas.size()};
  }

  static bool fully_periodic(const Periodicity& per) {
    return per.box[0] > 0 && per.box[1] > 0 && per.box[2] > 0;
  }
};

struct DensityParams;
struct ForceParams;
struct ForceStats;
struct DensityStats;
struct VelocityGradients;

// compute_density and compute_forces on a tree already built over the same positions (the run's
// hydro step builds one for both loops).
DensityStats density_on_tree(const GasTree& gt, Particles& p, const Particles& ghosts,
                             const Periodicity& per, const DensityParams& prm,
                             VelocityGradients* grad);
ForceStats forces_on_tree(const GasTree& gt, const Particles& p, const Particles& ghosts,
                          const Periodicity& per, const ForceParams& prm,
                          const VelocityGradients* grad, std::vector<double>& hax,
                          std::vector<double>& hay, std::vector<double>& haz,
                          std::vector<double>& dudt);

}  // namespace multizoom::sph
