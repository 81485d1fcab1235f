#pragma once
// Shared by the SPH benchmarks (bench_sph, sph_memory): the particle set, its converged smoothing
// lengths, one full step, and a walk that counts what the neighbour search examines.
//
// The set: n1^3 gas particles (n1 = round(cbrt(N))) on a cubic lattice in the periodic unit box,
// each displaced by a uniform random offset of up to +-1/4 of the spacing per axis (fixed seed), so
// that no two neighbourhoods are alike and the smoothing-length iteration has work to do, as in a
// glass. Masses 1/n, u = 1 (gamma = 5/3: sound speed c = 1.054), Gaussian velocities of r.m.s.
// 0.1 per axis (Mach 0.16: about half of the pairs approach, so the viscosity branch is taken).
// Particles are in Morton order, as the run loop keeps them. With SPH_SET=poisson in the
// environment the positions are uniform random in the box instead (Poisson: clumps and holes, the
// smoothing lengths spread over a factor of a few), the rest alike.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "gas_tree.hpp"  // src/sph: the tree the run shares between the two loops
#include "multizoom/core/morton.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/ics/random.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/hydro.hpp"

namespace bench {

inline constexpr double kGamma = 5.0 / 3.0;

inline multizoom::Periodicity unit_box() {
  multizoom::Periodicity per;
  per.box = {1.0, 1.0, 1.0};
  return per;
}

// Whether SPH_SET asks for the Poisson set ("lattice", the default, or "poisson"; anything else
// exits with status 2).
inline bool poisson_set() {
  const char* env = std::getenv("SPH_SET");
  const std::string v = env ? env : "lattice";
  if (v != "lattice" && v != "poisson") {
    std::fprintf(stderr, "SPH_SET: '%s' is not one of lattice, poisson\n", v.c_str());
    std::exit(2);
  }
  return v == "poisson";
}

inline multizoom::Particles jittered_lattice(std::size_t n_target, std::uint64_t seed = 31415) {
  const bool poisson = poisson_set();
  const auto n1 = static_cast<std::size_t>(std::lround(std::cbrt(static_cast<double>(n_target))));
  const std::size_t n = n1 * n1 * n1;
  const double dx = 1.0 / static_cast<double>(n1);
  multizoom::ics::Random rng(seed);
  auto gauss = [&rng] {  // Box-Muller
    return std::sqrt(-2.0 * std::log(rng.uniform_open())) *
           std::cos(2.0 * std::numbers::pi * rng.uniform());
  };
  auto wrap = [](double v) {
    v -= std::floor(v);
    return v >= 1.0 ? 0.0 : v;
  };
  multizoom::Particles p;
  p.resize(n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n1; ++i)
    for (std::size_t j = 0; j < n1; ++j)
      for (std::size_t l = 0; l < n1; ++l, ++k) {
        const double c[3] = {static_cast<double>(i), static_cast<double>(j),
                             static_cast<double>(l)};
        double* pos[3] = {&p.x[k], &p.y[k], &p.z[k]};
        for (int a = 0; a < 3; ++a)
          *pos[a] =
              poisson ? wrap(rng.uniform()) : wrap((c[a] + 0.5 + 0.5 * (rng.uniform() - 0.5)) * dx);
        p.vx[k] = 0.1 * gauss();
        p.vy[k] = 0.1 * gauss();
        p.vz[k] = 0.1 * gauss();
        p.mass[k] = 1.0 / static_cast<double>(n);
        p.u[k] = 1.0;
        p.id[k] = k + 1;
        p.type[k] = static_cast<std::uint8_t>(multizoom::Species::Gas);
      }
  multizoom::morton_reorder(p, {0.0, 0.0, 0.0}, 1.0);
  return p;
}

inline multizoom::sph::HydroParams hydro_params(double neighbours) {
  multizoom::sph::HydroParams h;
  h.density.neighbours = neighbours;
  h.forces.gamma = kGamma;
  return h;
}

// A time step of 0.1 H / c for the smallest H (Courant number 0.2 in Monaghan's h = H / 2).
inline double step_dt(const multizoom::Particles& p) {
  const double hmin = *std::min_element(p.hsml.begin(), p.hsml.end());
  return 0.1 * hmin / std::sqrt(kGamma * (kGamma - 1.0));
}

// One full step with every particle active: drift (periodic wrap), densities and smoothing lengths
// (starting from the previous H), forces and du/dt (what sph::hydro_step does), kick of v and u.
// Each phase's wall time is added to `timers` (drift, tree, density, forces, kick); `ws` is kept
// across steps, as the run keeps its HydroWorkspace (the gas tree rebuilt in place, the force
// loop's work storage). Returns the density stats.
inline multizoom::sph::DensityStats full_step(multizoom::Particles& p,
                                              const multizoom::Periodicity& per,
                                              const multizoom::sph::HydroParams& prm, double dt,
                                              multizoom::PhaseTimers& timers,
                                              multizoom::sph::HydroWorkspace& ws) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  std::optional<multizoom::ScopedPhase> phase;
  phase.emplace(timers, "drift");
  auto drift = [dt](double& x, double v) {
    x += dt * v;
    x -= std::floor(x);
    if (x >= 1.0) x = 0.0;
  };
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    drift(p.x[i], p.vx[i]);
    drift(p.y[i], p.vy[i]);
    drift(p.z[i], p.vz[i]);
  }
  // As the run's hydro_step: one gas tree for both loops.
  phase.emplace(timers, "tree");
  const multizoom::Particles none;
  const multizoom::sph::GasTree& gt = multizoom::sph::rebuilt_gas_tree(ws, p, none, per);
  phase.emplace(timers, "density");
  const multizoom::sph::DensityStats st =
      multizoom::sph::density_on_tree(gt, p, none, per, prm.density, nullptr);
  phase.emplace(timers, "forces");
  multizoom::sph::forces_on_tree(gt, p, none, per, prm.forces, nullptr, p.hax, p.hay, p.haz, p.dudt,
                                 ws.force_state);
  phase.emplace(timers, "kick");
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    p.vx[i] += dt * p.hax[i];
    p.vy[i] += dt * p.hay[i];
    p.vz[i] += dt * p.haz[i];
    p.u[i] = std::max(0.0, p.u[i] + dt * p.dudt[i]);
  }
  return st;
}

// What a range query of radius H examines: nodes whose cell is tested, leaves opened, candidate
// particles (every particle of an opened leaf) and those within H. The same traversal and
// acceptance test as multizoom::for_each_within, which does not report the first three.
struct WalkCount {
  double nodes = 0, leaves = 0, candidates = 0, within = 0;
};

inline WalkCount count_walk(const multizoom::Octree& t, const multizoom::Periodicity& per, double x,
                            double y, double z, double H, std::vector<std::uint32_t>& stack) {
  WalkCount c;
  stack.assign(1, 0);
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    c.nodes += 1;
    double e2 = 0;
    const double d[3] = {x - t.gx[i], y - t.gy[i], z - t.gz[i]};
    for (int a = 0; a < 3; ++a) {
      const double e = std::max(0.0, std::abs(per.wrap(d[a], a)) - t.half[i]);
      e2 += e * e;
    }
    if (e2 >= H * H) continue;
    if (!t.leaf(i)) {
      const auto f = static_cast<std::uint32_t>(t.first_child[i]);
      for (std::uint32_t ch = f; ch < f + t.n_child[i]; ++ch) stack.push_back(ch);
      continue;
    }
    c.leaves += 1;
    c.candidates += t.end[i] - t.begin[i];
    for (std::uint32_t j = t.begin[i]; j < t.end[i]; ++j) {
      const double dx = per.wrap(t.x[j] - x, 0), dy = per.wrap(t.y[j] - y, 1),
                   dz = per.wrap(t.z[j] - z, 2);
      if (dx * dx + dy * dy + dz * dz < H * H) c.within += 1;
    }
  }
  return c;
}

// The gas tree as the SPH loops build it (src/sph/gas_tree.hpp: root cube = the periodic box,
// leaves of at most 16 particles; `leaf` to try others).
inline void build_gas_tree(multizoom::Octree& t, const multizoom::Particles& p,
                           int leaf = multizoom::sph::kGasLeafSize) {
  build_octree(t, p.x.data(), p.y.data(), p.z.data(), p.mass.data(), p.size(), {0.0, 0.0, 0.0}, 1.0,
               leaf, false);  // as the gas tree: no moments
}

}  // namespace bench
