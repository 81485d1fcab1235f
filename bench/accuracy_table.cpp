// Error distribution of the tree against direct summation, for theta = 0.5, 0.7, 0.8, 1.0 with and
// without quadrupoles (geometric criterion), with the cost of each (see bench/README.md):
//  - the isolated Hernquist sphere N = 1e5 (tree_common.hpp, eps = 0.01 a): reference = direct
//    summation (double precision) on 2000 random targets; acceleration error |a - a_ref| / |a_ref|
//    and potential error |phi - phi_ref| / |phi_ref|;
//  - lambs30k (30,000 clustered particles, shared/data): the reference accelerations shipped with
//    the file (ReferenceAccelerationIsolated, and ReferenceAccelerationPeriodic with the unit box
//    periodic), eps = 0, all particles.
// Times: wall seconds and process CPU seconds of one full self-gravity computation (all targets),
// each the best of REPEAT (default 3), with THREADS OpenMP threads (default 1); with one thread the
// CPU time is the per-core cost, much less sensitive to other load than the wall time.
//
// Usage: accuracy_table [N]       (N of the Hernquist sphere, default 100000)
//   LAMBS_ONLY=1 skips the Hernquist sphere; EWALD_TABLE overrides gravity.ewald_table (64).
#include <hdf5.h>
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

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timed {
  double best_s, best_cpu_s;
  double node_int, part_int;  // per particle
};

Timed time_tree(const gravity::TreeSolver& solver, Particles& p, int repeat) {
  Timed t{1e300, 1e300, 0, 0};
  for (int r = 0; r < repeat; ++r) {
    const double t0 = multizoom::wall_seconds(), c0 = cpu_seconds();
    gravity::compute_self_gravity(solver, p);
    t.best_s = std::min(t.best_s, multizoom::wall_seconds() - t0);
    t.best_cpu_s = std::min(t.best_cpu_s, cpu_seconds() - c0);
  }
  const double n = static_cast<double>(p.size());
  t.node_int = static_cast<double>(solver.stats().cell_interactions) / n;
  t.part_int = static_cast<double>(solver.stats().particle_interactions) / n;
  return t;
}

std::vector<double> read_vec3(const std::string& file, const std::string& dset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file);
  const hid_t d = H5Dopen2(f, dset.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("no dataset " + dset + " in " + file);
  const hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  std::vector<double> v(dims[0] * 3);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

void header() {
  std::printf(
      "| theta | multipoles | acc. error median | 99th pct | max | pot. error median | "
      "node int./part. | particle int./part. | time (s) | CPU time (s) | particles/s (CPU) |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
}

}  // namespace

int main(int argc, char** argv) {
  multizoom::keep_freed_memory();  // as the multizoom executable (core/memory.hpp)
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const int threads = env_int("THREADS", 1);
  const int repeat = env_int("REPEAT", 3);
  omp_set_num_threads(threads);
  const double thetas[] = {0.5, 0.7, 0.8, 1.0};

  // ---- Hernquist sphere ----
  if (env_int("LAMBS_ONLY", 0) == 0) {
    Particles p = bench::hernquist(n);
    const auto sub = bench::random_subset(n, 2000, 31);
    std::vector<double> tx, ty, tz, rax(sub.size()), ray(sub.size()), raz(sub.size()),
        rpot(sub.size());
    for (std::size_t k : sub) {
      tx.push_back(p.x[k]);
      ty.push_back(p.y[k]);
      tz.push_back(p.z[k]);
    }
    gravity::Params gp;
    gp.softening = bench::kHernquistEps;
    omp_set_num_threads(2);
    const gravity::DirectSummation direct(gp);
    gravity::Sources s{p.x.data(), p.y.data(), p.z.data(), p.mass.data(), n};
    gravity::Targets t{tx.data(),  ty.data(),   tz.data(),  rax.data(), ray.data(),
                       raz.data(), rpot.data(), sub.size(), false,      false};
    direct.compute(s, t);
    // The targets are sources too: remove the self term -G m / eps of the potential.
    for (std::size_t k = 0; k < sub.size(); ++k) rpot[k] += gp.G * p.mass[sub[k]] / gp.softening;
    omp_set_num_threads(threads);

    std::printf(
        "Hernquist sphere, N = %zu, eps = %g a, reference: direct summation on %zu random "
        "targets; %d thread(s), best of %d\n\n",
        n, gp.softening, sub.size(), threads, repeat);
    header();
    for (bool quad : {true, false}) {
      for (double theta : thetas) {
        gp.opening_angle = theta;
        gp.quadrupole = quad;
        const gravity::TreeSolver tree(gp);
        const Timed tm = time_tree(tree, p, repeat);
        std::vector<double> ea, ep;
        for (std::size_t k = 0; k < sub.size(); ++k) {
          const std::size_t i = sub[k];
          const double dx = p.ax[i] - rax[k], dy = p.ay[i] - ray[k], dz = p.az[i] - raz[k];
          ea.push_back(std::sqrt(dx * dx + dy * dy + dz * dz) /
                       std::sqrt(rax[k] * rax[k] + ray[k] * ray[k] + raz[k] * raz[k]));
          ep.push_back(std::abs(p.pot[i] - rpot[k]) / std::abs(rpot[k]));
        }
        std::printf(
            "| %.1f | %s | %.3f%% | %.3f%% | %.2f%% | %.4f%% | %.0f | %.0f | %.3f | %.3f | %.3g "
            "|\n",
            theta, quad ? "quadrupole" : "monopole", 100 * bench::quantile(ea, 0.5),
            100 * bench::quantile(ea, 0.99), 100 * bench::quantile(ea, 1.0),
            100 * bench::quantile(ep, 0.5), tm.node_int, tm.part_int, tm.best_s, tm.best_cpu_s,
            static_cast<double>(n) / tm.best_cpu_s);
        std::fflush(stdout);
      }
    }
  }

  // ---- lambs30k ----
  const auto file = bench::data_file("lambs30k/lambs30k.hdf5");
  if (file.empty()) {
    std::printf("\nlambs30k/lambs30k.hdf5 not found (set MULTIZOOM_DATA): skipped\n");
    return 0;
  }
  multizoom::io::Snapshot snap = multizoom::io::read_snapshot(file);
  Particles& p = snap.particles;
  for (int periodic = 0; periodic < 2; ++periodic) {
    const std::string dset = periodic ? "/PartType1/ReferenceAccelerationPeriodic"
                                      : "/PartType1/ReferenceAccelerationIsolated";
    const std::vector<double> ref = read_vec3(file.string(), dset);
    gravity::Params gp;
    gp.softening = 0.0;
    gp.box = periodic ? 1.0 : 0.0;
    gp.ewald_table = env_int("EWALD_TABLE", gp.ewald_table);
    std::printf(
        "\nlambs30k (%zu particles), %s, eps = 0, reference: %s (all particles); %d "
        "thread(s), best of %d%s\n\n",
        p.size(), periodic ? "periodic unit box (Ewald)" : "isolated", dset.c_str(), threads,
        repeat, periodic ? (", ewald_table " + std::to_string(gp.ewald_table)).c_str() : "");
    std::printf(
        "| theta | multipoles | acc. error median | RMS | 99th pct | max | node int./part. | "
        "particle int./part. | time (s) | CPU time (s) "
        "|\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (bool quad : {true, false}) {
      for (double theta : thetas) {
        gp.opening_angle = theta;
        gp.quadrupole = quad;
        const gravity::TreeSolver tree(gp);
        const Timed tm = time_tree(tree, p, repeat);
        std::vector<double> ea;
        for (std::size_t i = 0; i < p.size(); ++i) {
          const double* r = &ref[3 * i];
          const double dx = p.ax[i] - r[0], dy = p.ay[i] - r[1], dz = p.az[i] - r[2];
          ea.push_back(std::sqrt(dx * dx + dy * dy + dz * dz) /
                       std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]));
        }
        std::printf(
            "| %.1f | %s | %.3f%% | %.3f%% | %.3f%% | %.2f%% | %.0f | %.0f | %.4f | %.4f |\n",
            theta, quad ? "quadrupole" : "monopole", 100 * bench::quantile(ea, 0.5),
            100 * bench::rms(ea), 100 * bench::quantile(ea, 0.99), 100 * bench::quantile(ea, 1.0),
            tm.node_int, tm.part_int, tm.best_s, tm.best_cpu_s);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
