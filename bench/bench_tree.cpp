// Tree gravity benchmarks (Google Benchmark), see bench/README.md:
//  - BM_TreeHernquist/N/threads: full self-gravity of the isolated Hernquist sphere
//    (tree_common.hpp), theta = 0.8, quadrupoles, eps = 0.01 a.
//  - BM_TreeClusteredBox/N/threads: the synthetic clustered periodic unit box, same settings plus
//    Ewald.
//  - BM_TreeGadgetBox/threads/relative: the GADGET-4 z = 0 box (32^3, L = 20 Mpc/h, eps = 0.025),
//    relative criterion (tolerance 0.005, previous accelerations valid) or theta = 0.8.
//  - BM_Kernel*: the interaction kernels (src/gravity/kernels.cpp) on synthetic lists:
//    interactions per second.
//  - BM_PeakFMA<C>: C = 8, 10, 12 independent AVX2 single-precision FMA chains, and
//    BM_PeakFMA512<C> (C = 8, 12, 16) the same with AVX-512 where built for it: the core's peak
//    flop rate for 256- and 512-bit vectors.
//  - BM_EwaldLookup: interpolations of the tabulated Ewald correction per second.
// Counters: particles/s (targets per wall second), node_int/part and part_int/part (interactions
// per particle from TreeStats), build_s and walk_s (seconds per computation, TreeStats; the walk
// includes the kernels and, when periodic, the Ewald correction), nodes/part.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>

#include "bench_main.hpp"

#if (defined(__AVX2__) && defined(__FMA__)) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "kernels.hpp"
#include "multizoom/gravity/tree.hpp"
#include "multizoom/io/snapshot.hpp"
#include "tree_common.hpp"

namespace {

using multizoom::Particles;
namespace gravity = multizoom::gravity;

// Particle sets are generated once per (kind, N) and shared by the thread counts.
const Particles& cached(int kind, std::size_t n) {
  static std::map<std::pair<int, std::size_t>, Particles> cache;
  auto it = cache.find({kind, n});
  if (it == cache.end())
    it =
        cache.emplace(std::pair{kind, n}, kind == 0 ? bench::hernquist(n) : bench::clustered_box(n))
            .first;
  return it->second;
}

void report(benchmark::State& state, const gravity::TreeSolver& solver, double n, double build,
            double walk, int threads) {
  const auto& st = solver.stats();
  const double iters = static_cast<double>(state.iterations());
  state.counters["particles/s"] = benchmark::Counter(n * iters, benchmark::Counter::kIsRate);
  state.counters["node_int/part"] = static_cast<double>(st.cell_interactions) / n;
  state.counters["part_int/part"] = static_cast<double>(st.particle_interactions) / n;
  state.counters["nodes/part"] = static_cast<double>(st.nodes) / n;
  state.counters["build_s"] = build / iters;
  state.counters["walk_s"] = walk / iters;
  state.counters["threads"] = threads;
}

void run_tree(benchmark::State& state, Particles& p, gravity::Params gp, int threads,
              bool previous_valid) {
  omp_set_num_threads(threads);
  // TREE_LEAF / TREE_GROUP override leaf_size / group_size (to explore them; defaults otherwise).
  if (const char* v = std::getenv("TREE_LEAF"); v && *v) gp.leaf_size = std::atoi(v);
  if (const char* v = std::getenv("TREE_GROUP"); v && *v) gp.group_size = std::atoi(v);
  state.counters["leaf"] = gp.leaf_size;
  state.counters["group"] = gp.group_size;
  const gravity::TreeSolver solver(gp);  // periodic: Ewald table loaded here, outside the timing
  if (previous_valid) gravity::compute_self_gravity(solver, p, false);  // accelerations to start
  double build = 0, walk = 0;
  for (auto _ : state) {
    gravity::compute_self_gravity(solver, p, previous_valid);
    build += solver.stats().build_s;
    walk += solver.stats().walk_s;
    benchmark::DoNotOptimize(p.ax.data());
    benchmark::ClobberMemory();
  }
  report(state, solver, static_cast<double>(p.size()), build, walk, threads);
}

void BM_TreeHernquist(benchmark::State& state) {
  Particles p = cached(0, static_cast<std::size_t>(state.range(0)));
  gravity::Params gp;
  gp.softening = bench::kHernquistEps;
  gp.opening_angle = 0.8;
  gp.quadrupole = state.range(2) != 0;
  run_tree(state, p, gp, static_cast<int>(state.range(1)), false);
}

void BM_TreeClusteredBox(benchmark::State& state) {
  Particles p = cached(1, static_cast<std::size_t>(state.range(0)));
  gravity::Params gp;
  gp.softening = bench::kBoxEps;
  gp.opening_angle = 0.8;
  gp.box = 1.0;
  run_tree(state, p, gp, static_cast<int>(state.range(1)), false);
}

void BM_TreeGadgetBox(benchmark::State& state) {
  const auto file = bench::data_file("gadget4-box/snap_N32_L20_z0.hdf5");
  if (file.empty()) {
    state.SkipWithError("gadget4-box/snap_N32_L20_z0.hdf5 not found (set MULTIZOOM_DATA)");
    return;
  }
  static multizoom::io::Snapshot snap = multizoom::io::read_snapshot(file);
  multizoom::io::check_inside_box(snap.particles, snap.info.box, file.string());
  Particles p = snap.particles;
  gravity::Params gp;
  gp.G = 43.0071;
  gp.softening = 0.025;
  gp.box = snap.info.box[0];
  const bool relative = state.range(1) != 0;
  if (relative) {
    gp.opening = gravity::Opening::Relative;
    gp.tolerance = 0.005;
  } else {
    gp.opening_angle = 0.8;
  }
  run_tree(state, p, gp, static_cast<int>(state.range(0)), relative);
}

BENCHMARK(BM_TreeHernquist)
    ->ArgNames({"N", "threads", "quad"})
    ->ArgsProduct({{100000, 1000000}, {1, 2}, {1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeClusteredBox)
    ->ArgNames({"N", "threads"})
    ->ArgsProduct({{100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeGadgetBox)
    ->ArgNames({"threads", "relative"})
    ->ArgsProduct({{1, 2}, {1, 0}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// ---- Kernels ------------------------------------------------------------------------------------

// The softening argument of group_kernel: a float eps^2 or a kernel::Softening (Plummer) struct,
// whichever the library's kernels.hpp declares.
struct PlummerEps2 {
  float eps2;
  template <class T>
  operator T() const {
    if constexpr (std::is_arithmetic_v<T>) {
      return static_cast<T>(eps2);
    } else {
      T s{};
      s.eps2 = eps2;
      return s;
    }
  }
};

// A group of `nt` targets within 0.05 of the origin and a list of `nl` sources (nodes or particles)
// at distances 0.3-1 (typical of accepted nodes relative to the group size), eps = 0.01.
struct KernelSetup {
  gravity::kernel::Lists lists;
  std::vector<float> tx, ty, tz, ax, ay, az, pot;
  std::vector<std::uint32_t> self;
  KernelSetup(std::size_t nt, std::size_t nl, bool cells) {
    multizoom::ics::Random rng(99);
    for (std::size_t k = 0; k < nt; ++k) {
      tx.push_back(static_cast<float>(0.1 * rng.uniform() - 0.05));
      ty.push_back(static_cast<float>(0.1 * rng.uniform() - 0.05));
      tz.push_back(static_cast<float>(0.1 * rng.uniform() - 0.05));
      self.push_back(std::numeric_limits<std::uint32_t>::max());
    }
    ax.resize(nt);
    ay.resize(nt);
    az.resize(nt);
    pot.resize(nt);
    for (std::size_t j = 0; j < nl; ++j) {
      double x, y, z;
      bench::isotropic(rng, 0.3 + 0.7 * rng.uniform(), x, y, z);
      const float m = static_cast<float>(1e-3 * (0.5 + rng.uniform()));
      if (cells) {
        const float q[6] = {1e-5f, 2e-6f, -3e-6f, -4e-6f, 1e-6f, 3e-6f};
        lists.add_cell(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), m, q);
      } else {
        lists.add_particle(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), m,
                           static_cast<std::uint32_t>(j));
      }
    }
  }
  void run(bool quadrupole) {
    gravity::kernel::group_kernel(lists, tx.data(), ty.data(), tz.data(), self.data(), tx.size(),
                                  PlummerEps2{1e-4f}, quadrupole, ax.data(), ay.data(), az.data(),
                                  pot.data());
    benchmark::DoNotOptimize(ax.data());
    benchmark::ClobberMemory();
  }
};

void kernel_bench(benchmark::State& state, bool cells, bool quadrupole) {
  const std::size_t nt = 64, nl = static_cast<std::size_t>(state.range(0));
  KernelSetup k(nt, nl, cells);
  for (auto _ : state) k.run(quadrupole);
  state.counters["interactions/s"] =
      benchmark::Counter(static_cast<double>(nt * nl) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

void BM_KernelQuadrupole(benchmark::State& state) {
  kernel_bench(state, true, true);
}
void BM_KernelMonopole(benchmark::State& state) {
  kernel_bench(state, true, false);
}
void BM_KernelParticles(benchmark::State& state) {
  kernel_bench(state, false, false);
}
BENCHMARK(BM_KernelQuadrupole)->ArgName("list")->Arg(256)->Arg(1024)->Arg(4096);
BENCHMARK(BM_KernelMonopole)->ArgName("list")->Arg(256)->Arg(1024)->Arg(4096);
BENCHMARK(BM_KernelParticles)->ArgName("list")->Arg(256)->Arg(1024)->Arg(4096);

// ---- Peak floating-point rate -------------------------------------------------------------------

#if defined(__AVX2__) && defined(__FMA__)
// C independent chains of 256-bit single-precision FMAs (x = x * a + b): C chains x 8 lanes x 2
// flops per loop iteration. 8 chains (the figure quoted) and 10, 12 to check that 8 covers the FMA
// latency: the peak is the best of them.
template <int C>
void BM_PeakFMA(benchmark::State& state) {
  const std::int64_t loops = 1 << 16;
  const __m256 a = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  __m256 x[C];
  for (int c = 0; c < C; ++c) x[c] = _mm256_set1_ps(1.0f + 0.1f * static_cast<float>(c));
  for (auto _ : state) {
    for (std::int64_t i = 0; i < loops; ++i) {
#pragma GCC unroll 16
      for (int c = 0; c < C; ++c) x[c] = _mm256_fmadd_ps(x[c], a, b);
    }
    for (int c = 0; c < C; ++c) benchmark::DoNotOptimize(x[c]);
  }
  state.counters["flops"] = benchmark::Counter(
      static_cast<double>(loops) * C * 8 * 2 * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_PeakFMA, 8);
BENCHMARK_TEMPLATE(BM_PeakFMA, 10);
BENCHMARK_TEMPLATE(BM_PeakFMA, 12);
#endif

#if defined(__AVX512F__)
// The same with 512-bit vectors (16 lanes), where the build targets AVX-512: the kernels are
// compiled for 512-bit vectors (src/gravity/CMakeLists.txt), so this is the peak they are held to.
template <int C>
void BM_PeakFMA512(benchmark::State& state) {
  const std::int64_t loops = 1 << 16;
  const __m512 a = _mm512_set1_ps(0.999999f), b = _mm512_set1_ps(1e-7f);
  __m512 x[C];
  for (int c = 0; c < C; ++c) x[c] = _mm512_set1_ps(1.0f + 0.1f * static_cast<float>(c));
  for (auto _ : state) {
    for (std::int64_t i = 0; i < loops; ++i) {
#pragma GCC unroll 16
      for (int c = 0; c < C; ++c) x[c] = _mm512_fmadd_ps(x[c], a, b);
    }
    for (int c = 0; c < C; ++c) benchmark::DoNotOptimize(x[c]);
  }
  state.counters["flops"] = benchmark::Counter(
      static_cast<double>(loops) * C * 16 * 2 * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_PeakFMA512, 8);
BENCHMARK_TEMPLATE(BM_PeakFMA512, 12);
BENCHMARK_TEMPLATE(BM_PeakFMA512, 16);
#endif

// ---- Ewald correction lookups -------------------------------------------------------------------

void BM_EwaldLookup(benchmark::State& state) {
  const gravity::EwaldTable table(64);
  multizoom::ics::Random rng(5);
  std::vector<std::array<double, 3>> r(4096);
  for (auto& v : r) v = {rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
  double sum = 0;
  for (auto _ : state) {
    for (const auto& v : r) sum += table.correction(v).f[0];
    benchmark::DoNotOptimize(sum);
  }
  state.counters["lookups/s"] =
      benchmark::Counter(static_cast<double>(r.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EwaldLookup);

}  // namespace

int main(int argc, char** argv) {
  return bench::run_benchmarks(argc, argv);
}
