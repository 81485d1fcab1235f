// The GADGET-4 z = 0 box (tests/data/gadget4-box/snap_N32_L20_z0.hdf5: 32^3 particles, L = 20
// Mpc/h, G = 43.0071, Plummer eps = 0.025 Mpc/h, periodic with Ewald) against GADGET-4's own
// figures for one full force computation with its relative opening criterion (tolerance 0.005):
// median error 0.29 %, 99th percentile 0.76 %, 0.83 s (median; 2 processes, tree + Ewald).
//
// Reference: DirectSummation with p.box = L (nearest image + Ewald correction) on 300 random
// targets. Error: |a - a_ref| / |a_ref|. For each setting: one force computation without previous
// accelerations (the relative criterion then starts with a geometric pass: "first"), then
// REPEAT (default 5) computations that use the previous result as |a_old| (as in a run); the time
// is the median of those, the errors are those of the last. The Ewald table is loaded/computed
// when the solver is made, outside the timing. THREADS (default 2) OpenMP threads; EWALD_CUT and
// EWALD_TABLE override gravity.ewald_cut (0.125) and gravity.ewald_table (64); SPLINE=1 uses
// GADGET's cubic-spline softening (h = 2.8 eps) in both the tree and the reference. "CPU s /
// thread": the process CPU time of a computation divided by THREADS (median), close to the wall
// time a quiet machine gives (OpenMP threads spin while they wait), far less sensitive to other
// load.
//
// Usage: gadget_box_compare [TOL ...]     (relative tolerances; default 0.005 0.01 0.02 0.03 0.05)
#include <omp.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "multizoom/core/memory.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/tree.hpp"
#include "multizoom/io/snapshot.hpp"
#include "tree_common.hpp"

namespace gravity = multizoom::gravity;
using multizoom::Particles;

namespace {
int env_int(const char* name, int dflt) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : dflt;
}
// CPU seconds of the whole process (all threads).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  multizoom::keep_freed_memory();  // as the multizoom executable (core/memory.hpp)
  const int threads = env_int("THREADS", 2);
  const int repeat = env_int("REPEAT", 5);
  std::vector<double> tols;
  for (int i = 1; i < argc; ++i) tols.push_back(std::atof(argv[i]));
  if (tols.empty()) tols = {0.005, 0.01, 0.02, 0.03, 0.05};

  const auto file = bench::data_file("gadget4-box/snap_N32_L20_z0.hdf5");
  if (file.empty()) {
    std::fprintf(stderr, "gadget4-box/snap_N32_L20_z0.hdf5 not found (set MULTIZOOM_DATA)\n");
    return 1;
  }
  multizoom::io::Snapshot snap = multizoom::io::read_snapshot(file);
  multizoom::io::check_inside_box(snap.particles, snap.info.box, file.string());
  Particles& p = snap.particles;
  const std::size_t n = p.size();

  gravity::Params gp;
  gp.G = 43.0071;
  gp.softening = 0.025;
  gp.box = snap.info.box[0];
  if (const char* v = std::getenv("EWALD_CUT"); v && *v) gp.ewald_cut = std::atof(v);
  if (const char* v = std::getenv("EWALD_TABLE"); v && *v) gp.ewald_table = std::atoi(v);
  if (const char* v = std::getenv("SPLINE"); v && *v == '1') gp.spline = true;

  // Reference on 300 random targets.
  const auto sub = bench::random_subset(n, 300, 17);
  std::vector<double> tx, ty, tz, rax(sub.size()), ray(sub.size()), raz(sub.size()),
      rpot(sub.size());
  for (std::size_t k : sub) {
    tx.push_back(p.x[k]);
    ty.push_back(p.y[k]);
    tz.push_back(p.z[k]);
  }
  omp_set_num_threads(threads);
  {
    const gravity::DirectSummation direct(gp);
    gravity::Sources s{p.x.data(), p.y.data(), p.z.data(), p.mass.data(), n};
    gravity::Targets t{tx.data(),  ty.data(),   tz.data(),  rax.data(), ray.data(),
                       raz.data(), rpot.data(), sub.size(), false,      false};
    direct.compute(s, t);
  }
  auto errors = [&](std::vector<double>& ea) {
    ea.clear();
    for (std::size_t k = 0; k < sub.size(); ++k) {
      const std::size_t i = sub[k];
      const double dx = p.ax[i] - rax[k], dy = p.ay[i] - ray[k], dz = p.az[i] - raz[k];
      ea.push_back(std::sqrt(dx * dx + dy * dy + dz * dz) /
                   std::sqrt(rax[k] * rax[k] + ray[k] * ray[k] + raz[k] * raz[k]));
    }
  };

  std::printf(
      "GADGET-4 z = 0 box: %zu particles, L = %g, eps = %g, %d thread(s); reference: direct "
      "Ewald summation on %zu random targets; time: median of %d; %s softening, ewald_cut %g, "
      "ewald_table %d\n\n",
      n, gp.box, gp.softening, threads, sub.size(), repeat,
      gp.spline ? "cubic-spline (GADGET's, h = 2.8 eps)" : "Plummer", gp.ewald_cut, gp.ewald_table);
  std::printf(
      "| criterion | first: median | first: 99th | first: time (s) | median | 99th pct | max | "
      "time (s) | CPU s / thread | particles/s | node int./part. | particle int./part. | groups "
      "|\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::printf("| GADGET-4, relative 0.005 | | | | 0.29%% | 0.76%% | | 0.83 | | %.3g | | | |\n",
              static_cast<double>(n) / 0.83);

  struct Setting {
    std::string name;
    gravity::Opening op;
    double value;
  };
  std::vector<Setting> settings;
  for (double tol : tols)
    settings.push_back(
        {"relative " + std::to_string(tol).substr(0, 6), gravity::Opening::Relative, tol});
  for (double th : {0.5, 0.7, 0.8})
    settings.push_back(
        {"geometric theta " + std::to_string(th).substr(0, 3), gravity::Opening::Geometric, th});
  for (const auto& st : settings) {
    gravity::Params q = gp;
    q.opening = st.op;
    if (st.op == gravity::Opening::Relative)
      q.tolerance = st.value;
    else
      q.opening_angle = st.value;
    const gravity::TreeSolver tree(q);  // Ewald table here (cached on disk)
    std::vector<double> ea;
    double t0 = multizoom::wall_seconds();
    gravity::compute_self_gravity(tree, p, false);
    const double first_s = multizoom::wall_seconds() - t0;
    errors(ea);
    const double first_med = bench::quantile(ea, 0.5), first_99 = bench::quantile(ea, 0.99);
    std::vector<double> times, cpus;
    const bool prev = st.op == gravity::Opening::Relative;
    for (int r = 0; r < repeat; ++r) {
      t0 = multizoom::wall_seconds();
      const double c0 = cpu_seconds();
      gravity::compute_self_gravity(tree, p, prev);
      times.push_back(multizoom::wall_seconds() - t0);
      cpus.push_back((cpu_seconds() - c0) / threads);
    }
    errors(ea);
    const double tmed = bench::quantile(times, 0.5);
    std::printf(
        "| %s | %.3f%% | %.3f%% | %.3f | %.3f%% | %.3f%% | %.2f%% | %.3f | %.3f | %.3g | %.0f | "
        "%.0f | %llu |\n",
        st.name.c_str(), 100 * first_med, 100 * first_99, first_s, 100 * bench::quantile(ea, 0.5),
        100 * bench::quantile(ea, 0.99), 100 * bench::quantile(ea, 1.0), tmed,
        bench::quantile(cpus, 0.5), static_cast<double>(n) / tmed,
        static_cast<double>(tree.stats().cell_interactions) / static_cast<double>(n),
        static_cast<double>(tree.stats().particle_interactions) / static_cast<double>(n),
        static_cast<unsigned long long>(tree.stats().groups));
    std::fflush(stdout);
  }
  return 0;
}
