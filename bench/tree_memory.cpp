// Peak memory of one tree force computation, in bytes per particle.
//
// Measured: the particle set is made first (multizoom::Particles, not counted), the resident set
// size is read (VmRSS), the peak counter is reset
// (echo 5 > /proc/self/clear_refs), one full self-gravity computation runs, and the new peak
// (VmHWM) gives the growth: (VmHWM - VmRSS before) / N, the extra memory the solver needs at its
// peak (sorted copies, keys, nodes, radix-sort buffers, build buffers, groups, per-thread lists).
// Large blocks are kept out of malloc's heap (fixed mmap threshold) so that freed memory is
// returned and measured again. Also printed: the sizes of the Octree's arrays (what persists
// through the walk; the walk adds a packed copy of the node data, see bench/README.md), from a
// separate build with the same input.
//
// Usage: tree_memory [hernquist|box] [N]      (default: hernquist 1000000); THREADS (default 1)
#include <malloc.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "memory_probe.hpp"
#include "multizoom/gravity/tree.hpp"
#include "multizoom/octree/octree.hpp"
#include "tree_common.hpp"

namespace gravity = multizoom::gravity;

namespace {

template <class V>
double bytes(const V& v) {
  return static_cast<double>(v.capacity() * sizeof(typename V::value_type));
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  const std::string kind = argc > 1 ? argv[1] : "hernquist";
  const std::size_t n = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1000000;
  const char* th = std::getenv("THREADS");
  omp_set_num_threads(th && *th ? std::atoi(th) : 1);
  const bool box = kind == "box";
  multizoom::Particles p = box ? bench::clustered_box(n) : bench::hernquist(n);
  gravity::Params gp;
  gp.softening = box ? bench::kBoxEps : bench::kHernquistEps;
  gp.box = box ? 1.0 : 0.0;
  const gravity::TreeSolver solver(gp);  // Ewald table (periodic) before the measurement

  malloc_trim(0);
  const long before = bench::status_kib("VmRSS");
  const bool reset = bench::reset_peak();
  gravity::compute_self_gravity(solver, p);
  const long peak = bench::status_kib("VmHWM");
  const double nd = static_cast<double>(n);
  std::printf(
      "%s N = %zu, %d thread(s): RSS before %.1f MiB, peak during the computation %.1f MiB%s\n",
      kind.c_str(), n, omp_get_max_threads(), before / 1024.0, peak / 1024.0,
      reset ? "" : " (peak counter not reset: includes the set-up)");
  std::printf(
      "peak growth: %.1f bytes per particle (the resident set before it, particle set and "
      "program: %.1f bytes per particle)\n",
      static_cast<double>(peak - before) * 1024.0 / nd, static_cast<double>(before) * 1024.0 / nd);
  const auto& st = solver.stats();
  std::printf("nodes: %llu (%.3f per particle), groups: %llu\n",
              static_cast<unsigned long long>(st.nodes), static_cast<double>(st.nodes) / nd,
              static_cast<unsigned long long>(st.groups));

  // The Octree's arrays (capacities), from a separate build of the same sources.
  multizoom::Octree t;
  std::array<double, 3> lo{};
  double size = 1.0;
  if (!box) multizoom::bounding_cube(p.x.data(), p.y.data(), p.z.data(), n, lo, size);
  multizoom::build_octree(t, p.x.data(), p.y.data(), p.z.data(), p.mass.data(), n, lo, size,
                          gp.leaf_size);
  const double part =
      bytes(t.x) + bytes(t.y) + bytes(t.z) + bytes(t.m) + bytes(t.index) + bytes(t.key);
  const double node = bytes(t.cx) + bytes(t.cy) + bytes(t.cz) + bytes(t.mass) + bytes(t.gx) +
                      bytes(t.gy) + bytes(t.gz) + bytes(t.half) + bytes(t.delta) + bytes(t.quad) +
                      bytes(t.trace2) + bytes(t.quadf) + bytes(t.first_child) + bytes(t.n_child) +
                      bytes(t.begin) + bytes(t.end);
  std::printf(
      "Octree arrays: sorted sources %.1f + nodes %.1f (%.0f bytes per node) = %.1f bytes "
      "per particle\n",
      part / nd, node / nd, node / static_cast<double>(t.n_nodes()), (part + node) / nd);
  return 0;
}
