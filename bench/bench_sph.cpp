// SPH benchmarks (Google Benchmark), see bench/README.md. On the jittered lattice of sph_common.hpp
// (periodic unit box, M4 kernel, gamma = 5/3, alpha = 1, beta = 2), for N in $SPH_N (default
// 100000; "100000 1000000" for both), 25, 48 and 64 neighbours, 1 and 2 threads:
//  - BM_SphTreeBuild/N/threads: the gas octree alone (leaves of 16, root = the box), as each of the
//    density and force loops builds it;
//  - BM_SphNeighbours/N/ngb/threads: the neighbour search alone: one range query of radius H (the
//    converged smoothing length) per particle with multizoom::for_each_within, the visit only
//    summing r^2; the tree is built outside the timing;
//  - BM_SphNeighboursOpen/N/48/threads: the same queries without minimum images (an open box:
//    Periodicity::wrap costs a division and a rounding per axis, skipped when the axis is open), to
//    measure what the periodic wrap costs; particles near the faces then find fewer neighbours, so
//    compare the time per candidate (cand/part);
//  - BM_SphNeighboursLeaf/N/48/1/leaf: the same queries on trees with leaves of at most 4, 8, 32
//    or 64 particles instead of 16 (fewer cells tested against more candidates);
//  - BM_SphGroupGather/N/ngb/threads: the grouped search that the density and force loops use
//    (src/sph/neighbour_groups.hpp): one walk per group of at most 32 targets gathering the
//    particles within 1.08 max H of the group's box; list/target = the list each target scans;
//  - BM_SphDensity/N/ngb/threads: compute_density with H on entry already converged for these
//    positions (its tree build, one walk with the kernel sums per particle, the tolerance test);
//  - BM_SphForces/N/ngb/threads: the force loop as the run calls it (a gas-tree build, the walk to
//    r < (H_i + H_j) / 2, pressure, viscosity, du/dt; its work storage kept across evaluations,
//    after one untimed evaluation that grows it);
//  - BM_SphStep/N/ngb/threads: a full step with every particle active, as the run's hydro step
//    does it (drift, one gas tree, the density loop from the previous H, the force loop on the same
//    tree, kick of v and u; dt = 0.1 H_min / c), the particles evolving from one iteration to the
//    next, after one untimed step that grows the workspace (a run's steady state: without it, a
//    one-iteration measurement at 1e6 includes page-faulting 64 MB of work storage); counters
//    tree_s, density_s, forces_s, drift_s, kick_s per step.
// Counters: items_per_second (particle updates per wall second), per_core (the same per thread),
// ngb_in_H (mean neighbours inside H, self included), and for the neighbour search cand/part (the
// particles of every leaf the walk opens), leaves/part and nodes/part (cells tested); for the step,
// drift_s, density_s, forces_s, kick_s (seconds per step), iters_max and iters_mean (most and mean
// H iterations per particle) and redone (fraction of particles whose H outgrew their own pair
// list).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "bench_main.hpp"
#include "multizoom/core/timers.hpp"
#include "neighbour_groups.hpp"
#include "sph_common.hpp"

namespace {

using multizoom::Particles;
namespace sph = multizoom::sph;

// A converged state per (N, neighbours): positions, H and rho from a cold density computation
// (2 threads), then forces (the step benchmark's starting accelerations).
const Particles& converged(std::size_t n, double ngb) {
  static std::map<std::pair<std::size_t, double>, std::unique_ptr<Particles>> cache;
  auto& slot = cache[{n, ngb}];
  if (!slot) {
    omp_set_num_threads(2);
    slot = std::make_unique<Particles>(bench::jittered_lattice(n));
    sph::hydro_step(*slot, bench::unit_box(), bench::hydro_params(ngb));
  }
  return *slot;
}

void BM_SphTreeBuild(benchmark::State& state, std::size_t n, int threads) {
  const Particles& p = converged(n, 48);
  omp_set_num_threads(threads);
  multizoom::Octree t;
  for (auto _ : state) {
    bench::build_gas_tree(t, p);
    benchmark::DoNotOptimize(t.x.data());
  }
  bench::rates(state, static_cast<double>(p.size()), threads);
  state.counters["nodes/part"] = static_cast<double>(t.n_nodes()) / static_cast<double>(p.size());
}

void BM_SphNeighbours(benchmark::State& state, std::size_t n, double ngb, int threads, bool open,
                      int leaf) {
  const Particles& p = converged(n, ngb);
  const multizoom::Periodicity per = open ? multizoom::Periodicity{} : bench::unit_box();
  multizoom::Octree t;
  bench::build_gas_tree(t, p, leaf);
  const auto np = static_cast<std::ptrdiff_t>(p.size());
  bench::WalkCount total;
  {
    std::vector<std::uint32_t> stack;
    for (std::ptrdiff_t i = 0; i < np; ++i) {
      const auto c = bench::count_walk(t, per, p.x[i], p.y[i], p.z[i], p.hsml[i], stack);
      total.nodes += c.nodes;
      total.leaves += c.leaves;
      total.candidates += c.candidates;
      total.within += c.within;
    }
  }
  omp_set_num_threads(threads);
  double within = 0;
  for (auto _ : state) {
    within = 0;
    double sum = 0;
#pragma omp parallel reduction(+ : within, sum)
    {
      std::vector<std::uint32_t> stack;
#pragma omp for schedule(dynamic, 64)
      for (std::ptrdiff_t i = 0; i < np; ++i)
        within += static_cast<double>(
            multizoom::for_each_within(t, per, p.x[i], p.y[i], p.z[i], p.hsml[i], stack,
                                       [&sum](std::uint32_t, double r2) { sum += r2; }));
    }
    benchmark::DoNotOptimize(sum);
  }
  const double nd = static_cast<double>(np);
  bench::rates(state, nd, threads);
  state.counters["ngb_in_H"] = within / nd;
  state.counters["cand/part"] = total.candidates / nd;
  state.counters["leaves/part"] = total.leaves / nd;
  state.counters["nodes/part"] = total.nodes / nd;
}

// The grouped search of the SPH loops (src/sph/neighbour_groups.hpp, private): groups of at most
// kGroupSize targets (tree nodes), one walk per group gathering every particle within
// R = 1.08 max H of the group's bounding box (the density loop's radius), at the converged H.
void BM_SphGroupGather(benchmark::State& state, std::size_t n, double ngb, int threads) {
  const Particles& p = converged(n, ngb);
  const multizoom::Periodicity per = bench::unit_box();
  multizoom::Octree t;
  bench::build_gas_tree(t, p);
  const std::vector<sph::TargetRange> groups = sph::target_groups(t, sph::kGroupSize);
  const std::vector<sph::WalkCell> cells = sph::walk_cells(t);
  const auto ng = static_cast<std::ptrdiff_t>(groups.size());
  omp_set_num_threads(threads);
  double scanned = 0;  // sum over targets of their group's list length
  for (auto _ : state) {
    scanned = 0;
#pragma omp parallel reduction(+ : scanned)
    {
      std::vector<std::uint32_t> stack;
      sph::Candidates cand;
#pragma omp for schedule(dynamic, 1)
      for (std::ptrdiff_t g = 0; g < ng; ++g) {
        const auto grp = groups[static_cast<std::size_t>(g)];
        double R = 0;
        for (std::uint32_t j = grp.begin; j < grp.end; ++j) R = std::max(R, p.hsml[t.index[j]]);
        R *= 1.08;
        const sph::GroupBox box = sph::group_box(t, grp);
        sph::gather(
            t, cells, per, box, [R](const sph::WalkCell&) { return R; }, stack, cand);
        scanned += static_cast<double>(cand.n) * (grp.end - grp.begin);
      }
    }
  }  // scanned is used below: nothing to keep alive (DoNotOptimize on a double garbles it, GCC 12)
  const double nd = static_cast<double>(p.size());
  bench::rates(state, nd, threads);
  state.counters["targets/group"] = nd / static_cast<double>(ng);
  state.counters["list/target"] = scanned / nd;
}

void BM_SphDensity(benchmark::State& state, std::size_t n, double ngb, int threads) {
  Particles p = converged(n, ngb);
  const auto prm = bench::hydro_params(ngb);
  omp_set_num_threads(threads);
  sph::DensityStats st;
  for (auto _ : state) {
    st = sph::compute_density(p, bench::unit_box(), prm.density);
    benchmark::DoNotOptimize(p.rho.data());
  }
  bench::rates(state, static_cast<double>(p.size()), threads);
  state.counters["ngb_in_H"] = st.mean_neighbours;
  state.counters["iters_max"] = st.max_iterations_used;
}

void BM_SphForces(benchmark::State& state, std::size_t n, double ngb, int threads) {
  Particles p = converged(n, ngb);
  const auto prm = bench::hydro_params(ngb);
  omp_set_num_threads(threads);
  const Particles none;
  sph::GasTree gt;             // rebuilt in place,
  multizoom::Scratch scratch;  // and kept across evaluations, as the run's HydroWorkspace
  auto evaluate = [&] {
    gt.build(p, none, bench::unit_box());
    sph::forces_on_tree(gt, p, none, bench::unit_box(), prm.forces, nullptr, p.hax, p.hay, p.haz,
                        p.dudt, scratch);
  };
  evaluate();  // untimed: the work storage grown (and page-faulted) once, as in a running run
  for (auto _ : state) {
    evaluate();
    benchmark::DoNotOptimize(p.hax.data());
  }
  bench::rates(state, static_cast<double>(p.size()), threads);
}

void BM_SphStep(benchmark::State& state, std::size_t n, double ngb, int threads) {
  Particles p = converged(n, ngb);
  const auto prm = bench::hydro_params(ngb);
  const multizoom::Periodicity per = bench::unit_box();
  const double dt = bench::step_dt(p);
  omp_set_num_threads(threads);
  multizoom::PhaseTimers timers;
  sph::HydroWorkspace ws;
  sph::DensityStats st;
  int iters_max = 0;
  double iters = 0, widened = 0;
  // One untimed step first: the workspace grown (and page-faulted) once, as in a running run.
  {
    multizoom::PhaseTimers warm;
    bench::full_step(p, per, prm, dt, warm, ws);
  }
  for (auto _ : state) {
    st = bench::full_step(p, per, prm, dt, timers, ws);
    iters_max = std::max(iters_max, st.max_iterations_used);
    iters += st.mean_iterations;
    widened += static_cast<double>(st.widened_lists + st.per_target_queries);
  }
  bench::rates(state, static_cast<double>(p.size()), threads);
  const double it = static_cast<double>(state.iterations());
  for (const auto& [phase, s] : timers.phases()) state.counters[phase + "_s"] = s / it;
  state.counters["ngb_in_H"] = st.mean_neighbours;
  state.counters["iters_max"] = iters_max;
  state.counters["iters_mean"] = iters / it;
  state.counters["redone"] = widened / (it * static_cast<double>(p.size()));
}

}  // namespace

int main(int argc, char** argv) {
  for (std::size_t n : bench::sizes()) {
    const std::string sn = "/N:" + std::to_string(n);
    for (int th : {1, 2})
      bench::add("BM_SphTreeBuild" + sn + "/threads:" + std::to_string(th), BM_SphTreeBuild, n, th);
    for (double ngb : {25.0, 48.0, 64.0})
      for (int th : {1, 2}) {
        const std::string s =
            sn + "/ngb:" + std::to_string(static_cast<int>(ngb)) + "/threads:" + std::to_string(th);
        bench::add("BM_SphNeighbours" + s, BM_SphNeighbours, n, ngb, th, false, 16);
        if (ngb == 48.0)
          bench::add("BM_SphNeighboursOpen" + s, BM_SphNeighbours, n, ngb, th, true, 16);
        if (ngb == 48.0 && th == 1)
          for (int leaf : {4, 8, 32, 64})
            bench::add("BM_SphNeighboursLeaf" + s + "/leaf:" + std::to_string(leaf),
                       BM_SphNeighbours, n, ngb, th, false, leaf);
        bench::add("BM_SphGroupGather" + s, BM_SphGroupGather, n, ngb, th);
        bench::add("BM_SphDensity" + s, BM_SphDensity, n, ngb, th);
        bench::add("BM_SphForces" + s, BM_SphForces, n, ngb, th);
        bench::add("BM_SphStep" + s, BM_SphStep, n, ngb, th);
      }
  }
  return bench::run_benchmarks(argc, argv);
}
