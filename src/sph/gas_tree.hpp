#pragma once
// Private: the SPH members of a Particles set (a selection of its gas: all gas by default) plus the
// ghosts, and one octree over all of them, as the density and force loops both need them. Members
// are numbered 0..n_gas-1 for the selected particles of p (in the selection's order) and n_gas..
// for the ghosts; tree.index[j] is that member number. The root cube is the periodic box when
// every axis is periodic, else the bounding cube. The velocities and energies of p's members are
// read through `kin` (p's own arrays, or the run's predicted ones).
#include <algorithm>
#include <memory>
#include <span>
#include <vector>

#include "multizoom/core/parallel.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/core/scratch.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/hydro.hpp"

namespace multizoom::sph {

// Leaf size of the gas tree. 48: a cell holding a little more than a target group (32) stays one
// leaf instead of splitting into eight of a few members each, which each group walk would test
// and open one by one. Measured at 1e6 particles, 48 neighbours, one thread (bench/README.md):
// 32 -> 48 cut the step by 10 % on a jittered lattice and 24 % on a Poisson set; 64 is within the
// noise of 48; 16 and 24 are slower than 32.
inline constexpr int kGasLeafSize = 48;

struct GasTree {
  std::vector<std::size_t> gas;  // indices of the gas particles in p (members 0..n_gas-1)
  std::size_t n_ghost = 0;       // ghosts are members n_gas..n_gas+n_ghost-1, index k - n_gas
  Octree tree;                   // over every member (topology, cells and members only)

  Kinematics kin;  // velocities and energies of p's members (indexed as p)

  GasTree() = default;
  GasTree(const Particles& p, const Particles& ghosts, const Periodicity& per) {
    build(p, ghosts, per);
  }

  // (Re)builds over the gas of p and the ghosts, reusing the arrays of an earlier build.
  void build(const Particles& p, const Particles& ghosts, const Periodicity& per) {
    const std::size_t np = p.size();
    gas.resize(np);
    std::size_t ng = 0;
    for (std::size_t i = 0; i < np; ++i) {
      gas[ng] = i;
      ng += p.type[i] == static_cast<std::uint8_t>(Species::Gas) ? 1 : 0;
    }
    gas.resize(ng);
    finish_build(p, ghosts, per, {});
  }

  // (Re)builds over the members `members` of p (indices, increasing) and the ghosts.
  void build(const Particles& p, std::span<const std::size_t> members, const Particles& ghosts,
             const Periodicity& per, const Kinematics& view) {
    gas.assign(members.begin(), members.end());
    finish_build(p, ghosts, per, view);
  }

 private:
  void finish_build(const Particles& p, const Particles& ghosts, const Periodicity& per,
                    const Kinematics& view) {
    const std::size_t np = p.size();
    kin = view.vx ? view : Kinematics{p.vx.data(), p.vy.data(), p.vz.data(), p.u.data()};
    n_ghost = 0;
    if (gas.empty()) {
      tree = Octree{};
      return;  // ghosts alone need nothing computed
    }
    n_ghost = ghosts.size();
    const std::size_t n = gas.size() + n_ghost;
    // Members' coordinates: p's own arrays when every particle is a member and there are no
    // ghosts, else copies (filled in parallel). (n == np alone is not enough: as many ghosts as
    // non-members also give n == np.)
    const double *x = p.x.data(), *y = p.y.data(), *z = p.z.data(), *m = p.mass.data();
    if (!(n_ghost == 0 && gas.size() == np)) {
      for (auto* v : {&cx_, &cy_, &cz_, &cm_}) v->resize(n);
      const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
      for (std::ptrdiff_t ks = 0; ks < sn; ++ks) {
        const std::size_t k = static_cast<std::size_t>(ks);
        const auto [src, i] = member(p, ghosts, k);
        cx_[k] = src->x[i];
        cy_[k] = src->y[i];
        cz_[k] = src->z[i];
        cm_[k] = src->mass[i];
      }
      x = cx_.data(), y = cy_.data(), z = cz_.data(), m = cm_.data();
    }
    std::array<double, 3> lo{};
    double size = 0;
    if (fully_periodic(per)) {
      size = std::max({per.box[0], per.box[1], per.box[2]});
    } else {
      bounding_cube(x, y, z, n, lo, size);
    }
    build_octree(tree, x, y, z, m, n, lo, size, kGasLeafSize, false);
  }

 public:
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

 private:
  std::vector<double> cx_, cy_, cz_, cm_;  // members' coordinates and masses when copied
};

// The workspace's gas tree, (re)built over all the gas of p and the ghosts.
inline GasTree& rebuilt_gas_tree(HydroWorkspace& ws, const Particles& p, const Particles& ghosts,
                                 const Periodicity& per) {
  if (!ws.tree) ws.tree = std::make_unique<GasTree>();
  ws.tree->build(p, ghosts, per);
  return *ws.tree;
}

// The workspace's gas tree, (re)built over the members of p and the ghosts (created on first use).
inline GasTree& rebuilt_gas_tree(HydroWorkspace& ws, const Particles& p,
                                 std::span<const std::size_t> members, const Particles& ghosts,
                                 const Periodicity& per, const Kinematics& kin) {
  if (!ws.tree) ws.tree = std::make_unique<GasTree>();
  ws.tree->build(p, members, ghosts, per, kin);
  return *ws.tree;
}

struct DensityParams;
struct ForceParams;
struct ForceStats;
struct DensityStats;
struct VelocityGradients;

// compute_density and compute_forces on a tree already built over the same positions (the run's
// hydro step builds one for both loops); the force loop's per-particle state lives in `scratch`
// (kept across steps by the caller: HydroWorkspace).
DensityStats density_on_tree(const GasTree& gt, Particles& p, const Particles& ghosts,
                             const Periodicity& per, const DensityParams& prm,
                             VelocityGradients* grad);
ForceStats forces_on_tree(const GasTree& gt, const Particles& p, const Particles& ghosts,
                          const Periodicity& per, const ForceParams& prm,
                          const VelocityGradients* grad, std::vector<double>& hax,
                          std::vector<double>& hay, std::vector<double>& haz,
                          std::vector<double>& dudt, Scratch& scratch,
                          double* h_over_vsig = nullptr);

}  // namespace multizoom::sph
