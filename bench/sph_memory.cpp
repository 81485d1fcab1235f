// Peak memory of one full SPH step (drift, densities, forces, kick), in bytes per particle.
//
// As tree_memory: the particle set is made and its smoothing lengths converged first (a cold
// density computation and forces), the resident set size is read (VmRSS), the peak counter is
// reset (echo 5 > /proc/self/clear_refs), one full step runs with H from the previous step, and
// the new peak (VmHWM) gives the growth: the extra memory the density and force loops need at
// their peak (gas index, sorted copies, keys, nodes, per-particle state in tree order, the largest
// H per node, per-thread stacks). Large blocks are kept out of malloc's heap (fixed mmap
// threshold) so that freed memory is returned and measured again. Also printed: the whole peak
// resident set per particle (particle set, program and libraries included), the figure comparable
// with a code's total memory.
//
// Usage: sph_memory [N] [neighbours]      (default: 1000000 48); THREADS (default 1)
#include <malloc.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>

#include "memory_probe.hpp"
#include "multizoom/core/fields.hpp"
#include "sph_common.hpp"

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  const std::size_t n_target = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const double ngb = argc > 2 ? std::atof(argv[2]) : 48.0;
  const char* th = std::getenv("THREADS");
  omp_set_num_threads(th && *th ? std::atoi(th) : 1);
  multizoom::Particles p = bench::jittered_lattice(n_target);
  const auto per = bench::unit_box();
  const auto prm = bench::hydro_params(ngb);
  multizoom::sph::hydro_step(p, per, prm);
  const double dt = bench::step_dt(p);
  multizoom::PhaseTimers timers;

  malloc_trim(0);
  const long before = bench::status_kib("VmRSS");
  const bool reset = bench::reset_peak();
  multizoom::sph::HydroWorkspace ws;  // the run's work storage: part of the step's peak
  const auto st = bench::full_step(p, per, prm, dt, timers, ws);
  const long peak = bench::status_kib("VmHWM");
  const double nd = static_cast<double>(p.size());
  const double set_bytes =
      static_cast<double>(p.size()) * static_cast<double>(multizoom::particle_bytes());
  std::printf(
      "N = %zu, %g neighbours (%.1f inside H), %d thread(s): RSS before %.1f MiB, peak %.1f "
      "MiB%s\n",
      p.size(), ngb, st.mean_neighbours, omp_get_max_threads(), before / 1024.0, peak / 1024.0,
      reset ? "" : " (peak counter not reset: includes the set-up)");
  std::printf(
      "peak growth during the step: %.1f bytes per particle; whole peak resident set: %.1f "
      "bytes per particle (of which the Particles arrays %.1f)\n",
      static_cast<double>(peak - before) * 1024.0 / nd, static_cast<double>(peak) * 1024.0 / nd,
      set_bytes / nd);
  return 0;
}
