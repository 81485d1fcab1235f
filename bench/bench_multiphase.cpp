// Multiphase benchmarks (Google Benchmark), see bench/README.md. On the jittered lattice of
// sph_common.hpp (periodic unit box) for N in $SPH_N (default 100000; "1000000" for the issue's
// figure), 1 and 2 threads:
//  - BM_CoolingStep/N/threads: the cooling module's source term over one step for N warm gas
//    particles (wss09 at 0.1 Z_sun, physical units kpc / 1e10 Msun / km/s, n_H about 0.1 cm^-3,
//    T from 1e5 to 1e7 K across the set, a step of 1 Myr: most particles cool within one bin, some
//    cross many), the module's own loop (make, then sources) as the run calls it;
//  - BM_SphStep/N/48/threads: the full SPH step of bench_sph (density and forces on one tree,
//    drift and kick), 48 neighbours, for the ratio cooling / SPH in the same program;
//  - BM_ColdDensity/N/48/threads: the kernel density of N cold particles (sph::density_of, the
//    phases module's loop);
//  - BM_StickyStep/N/threads: one step of sticky collisions among the same N cold particles
//    (Gaussian velocities of r.m.s. 0.1 per axis, radius half the mean spacing, drift 0.25 spacing
//    per r.m.s. speed): the cell list over the cold set, the swept search and the collisions;
//    counter collisions_per_s.
#include <benchmark/benchmark.h>
#include <omp.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "bench_main.hpp"
#include "multizoom/cooling/module.hpp"
#include "multizoom/core/ids.hpp"
#include "multizoom/module/module.hpp"
#include "multizoom/sticky/module.hpp"
#include "sph_common.hpp"

namespace {

using multizoom::Particles;
namespace sph = multizoom::sph;
namespace module = multizoom::module;

std::string fmt_g(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

const Particles& converged(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Particles>> cache;
  auto& slot = cache[n];
  if (!slot) {
    omp_set_num_threads(2);
    slot = std::make_unique<Particles>(bench::jittered_lattice(n));
    sph::hydro_step(*slot, bench::unit_box(), bench::hydro_params(48));
  }
  return *slot;
}

void BM_CoolingStep(benchmark::State& state, std::size_t n, int threads, double n_h, double z_sun) {
  Particles base = converged(n);
  module::Frame frame;
  frame.units = multizoom::Units::from_cgs(3.085678e21, 1.98847e43, 1e5);
  frame.box = {1, 1, 1};
  frame.periodic = true;
  // rho = 1 (internal) is 6.8e-22 g / cm^3: scale to n_H ~ 0.1 cm^-3.
  const double rho_scale = n_h * 1.67262e-24 / 0.76 / 6.77e-22;
  multizoom::cooling::Params prm;
  prm.model = multizoom::cooling::Model::Wss09;
  const multizoom::cooling::Thermodynamics th(frame, prm);
  for (std::size_t i = 0; i < base.size(); ++i) {
    base.rho[i] *= rho_scale;
    base.metallicity[i] = z_sun * 0.0129;
    const double T = std::pow(10.0, 5.0 + 2.0 * static_cast<double>(i % 997) / 996.0);
    base.u[i] = th.run_energy_of_temperature(T, 1.0);
  }
  const YAML::Node used = YAML::Load(
      "cooling: {enabled: true, model: wss09, hydrogen_fraction: 0.76, solar_metallicity: "
      "0.0129}");
  Particles p = base, ghosts;
  multizoom::IdAllocator ids;
  module::World w(p, ghosts, ids, frame);
  auto m = multizoom::cooling::make(used, frame, p);
  const double myr = 3.15576e13 / frame.units.time_in_s();
  omp_set_num_threads(threads);
  std::uint64_t step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    p.u = base.u;  // every iteration cools the same states
    state.ResumeTiming();
    m->sources(w, {++step, 0.0, myr, 1.0, 1.0, myr});
    benchmark::DoNotOptimize(p.u.data());
  }
  bench::rates(state, static_cast<double>(n), threads);
}

void BM_SphStep(benchmark::State& state, std::size_t n, int threads) {
  Particles p = converged(n);
  const auto prm = bench::hydro_params(48);
  const multizoom::Periodicity per = bench::unit_box();
  const double dt = bench::step_dt(p);
  omp_set_num_threads(threads);
  multizoom::PhaseTimers timers;
  sph::HydroWorkspace ws;
  bench::full_step(p, per, prm, dt, timers, ws);  // untimed: the workspace grown once
  for (auto _ : state) bench::full_step(p, per, prm, dt, timers, ws);
  bench::rates(state, static_cast<double>(n), threads);
}

// Cold particles: the lattice with its converged H, Gaussian velocities of r.m.s. 0.1.
Particles cold_set(std::size_t n) {
  Particles p = converged(n);
  for (auto& ph : p.phase) ph = 1;
  return p;
}

void BM_ColdDensity(benchmark::State& state, std::size_t n, int threads) {
  Particles p = cold_set(n);
  std::vector<std::size_t> members(p.size());
  for (std::size_t i = 0; i < members.size(); ++i) members[i] = i;
  sph::HydroWorkspace ws;
  const auto prm = bench::hydro_params(48);
  omp_set_num_threads(threads);
  sph::density_of(p, members, bench::unit_box(), prm.density, ws);  // untimed warm-up
  for (auto _ : state) {
    sph::density_of(p, members, bench::unit_box(), prm.density, ws);
    benchmark::DoNotOptimize(p.rho.data());
  }
  bench::rates(state, static_cast<double>(n), threads);
}

void BM_StickyStep(benchmark::State& state, std::size_t n, int threads) {
  const Particles base = cold_set(n);
  std::vector<std::size_t> members(base.size());
  for (std::size_t i = 0; i < members.size(); ++i) members[i] = i;
  const double spacing = std::cbrt(1.0 / static_cast<double>(n));
  multizoom::sticky::Params prm;
  prm.enabled = true;
  prm.radius = 0.5 * spacing;
  const double drift = 0.25 * spacing / (0.1 * std::sqrt(3.0));
  omp_set_num_threads(threads);
  std::uint64_t collided = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Particles p = base;
    state.ResumeTiming();
    const auto st =
        multizoom::sticky::collide_step(p, members, bench::unit_box(), drift, prm, prm.radius);
    collided += st.collided;
    benchmark::DoNotOptimize(p.vx.data());
  }
  bench::rates(state, static_cast<double>(n), threads);
  state.counters["collisions_per_s"] =
      benchmark::Counter(static_cast<double>(collided), benchmark::Counter::kIsRate);
  state.counters["collided_fraction"] =
      2.0 * static_cast<double>(collided) /
      (static_cast<double>(n) * static_cast<double>(state.iterations()));
}

}  // namespace

int main(int argc, char** argv) {
  for (std::size_t n : bench::sizes()) {
    const std::string sn = "/N:" + std::to_string(n);
    for (int th : {1, 2}) {
      const std::string s = sn + "/threads:" + std::to_string(th);
      for (double nh : {1e-3, 0.1})
        for (double zz : {0.0, 0.1})
          bench::add("BM_CoolingStep" + s + "/nH:" + fmt_g(nh) + "/Z:" + fmt_g(zz), BM_CoolingStep,
                     n, th, nh, zz);
      bench::add("BM_SphStep" + sn + "/ngb:48/threads:" + std::to_string(th), BM_SphStep, n, th);
      bench::add("BM_ColdDensity" + sn + "/ngb:48/threads:" + std::to_string(th), BM_ColdDensity, n,
                 th);
      bench::add("BM_StickyStep" + s, BM_StickyStep, n, th);
    }
  }
  return bench::run_benchmarks(argc, argv);
}
