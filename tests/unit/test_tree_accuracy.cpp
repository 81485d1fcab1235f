// The acceptance cases of the tree solver at full size (label `long`; a minute or two on 2 cores).
// Each case prints a table of the relative acceleration error |a_tree - a_ref| / |a_ref| (median,
// 99th percentile, maximum), the potential error where it is meaningful, and the interactions per
// particle (TreeStats), for theta = 0.5, 0.7, 0.8, 1.0 with and without quadrupoles, then checks
// the thresholds of the issue:
//  - isolated Hernquist sphere, N = 1e5, eps = 0.01 a, against direct summation on 2000 random
//    particles: theta = 0.8 with quadrupoles, median below 0.25%, 99th percentile below 1%,
//    potential median below 0.25%;
//  - lambs30k (30000 particles of a cosmological box, from the N-BodyShop tests; G = 1, eps = 0)
//    against its reference accelerations, isolated and periodic;
//  - the GADGET-4 z = 0 box (read with io::read_snapshot exactly as GADGET-4 wrote it) against
//    periodic direct summation (nearest image plus the tabulated Ewald correction, whose accuracy
//    against the exact Ewald sum test_ewald checks) on 300 random particles: theta = 0.8 with
//    quadrupoles, median below 1%, 99th percentile below 5%; the relative criterion with tolerance
//    0.005 at least as accurate as GADGET-4's with the same criterion on this box (median 0.29%,
//    99th percentile 0.76%).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "multizoom/io/snapshot.hpp"
#include "tree_test_common.hpp"

namespace gr = multizoom::gravity;
namespace fs = std::filesystem;
using namespace treetest;

namespace {

const fs::path kData = MULTIZOOM_TEST_DATA;

// One row of the error table.
struct Row {
  std::string label;
  Errors err;
  double interactions = 0;
};

void print_table(const char* title, const std::vector<Row>& rows, bool with_pot) {
  std::printf("\n%s\n", title);
  std::printf("  %-40s %10s %10s %10s %10s %10s %14s\n", "configuration", "median", "p99", "rms",
              "max", with_pot ? "pot median" : "", "interactions");
  for (const Row& r : rows) {
    std::printf("  %-40s %9.4f%% %9.4f%% %9.4f%% %9.4f%%", r.label.c_str(), 100 * r.err.median,
                100 * r.err.p99, 100 * r.err.rms, 100 * r.err.max);
    if (with_pot)
      std::printf(" %9.4f%%", 100 * r.err.pot_median);
    else
      std::printf(" %10s", "");
    std::printf(" %14.0f\n", r.interactions);
  }
  std::fflush(stdout);
}

// Tree self-gravity of `c` with `p` (and, when given, the previous accelerations), its errors on
// particles `idx` against `ref`.
Row tree_row(const std::string& label, const gr::Params& p, const Cloud& c,
             const std::vector<std::size_t>& idx, const Result& ref,
             const Result* previous = nullptr, Result* out = nullptr) {
  gr::TreeSolver tree(p);
  Result r = self_gravity(tree, c, previous);
  const auto& st = tree.stats();
  Row row{label, errors(r, idx, ref),
          double(st.cell_interactions + st.particle_interactions) / double(c.size())};
  if (out) *out = std::move(r);
  return row;
}

// The geometric rows: theta = 0.5, 0.7, 0.8, 1.0, with and without quadrupoles.
std::vector<Row> geometric_rows(gr::Params p, const Cloud& c, const std::vector<std::size_t>& idx,
                                const Result& ref) {
  std::vector<Row> rows;
  for (bool quad : {true, false})
    for (double theta : {0.5, 0.7, 0.8, 1.0}) {
      p.opening = gr::Opening::Geometric;
      p.opening_angle = theta;
      p.quadrupole = quad;
      char label[64];
      std::snprintf(label, sizeof label, "theta %.1f %s", theta, quad ? "quadrupole" : "monopole");
      rows.push_back(tree_row(label, p, c, idx, ref));
    }
  return rows;
}

const Row& find(const std::vector<Row>& rows, const std::string& label) {
  for (const Row& r : rows)
    if (r.label == label) return r;
  throw std::runtime_error("no row " + label);
}

std::vector<double> read_doubles(const fs::path& file, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t s = H5Dget_space(d);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

Cloud cloud_of(const multizoom::Particles& p) {
  Cloud c;
  for (std::size_t i = 0; i < p.size(); ++i) c.add(p.x[i], p.y[i], p.z[i], p.mass[i]);
  return c;
}

}  // namespace

// Isolated Hernquist sphere, N = 1e5, a = 1, eps = 0.01 a, against direct summation (double
// precision, tested in test_gravity) on 2000 random particles.
TEST(TreeAccuracy, HernquistN1e5) {
  const Cloud c = hernquist(100000, 1.0, 2024);
  const auto idx = sample(c.size(), 2000, 99);
  gr::Params p = tree_params(1.0, 0.01, 0.8, true);
  const Result ref = direct_on_subset(p, c, idx);
  std::vector<Row> rows = geometric_rows(p, c, idx, ref);
  p.opening = gr::Opening::Relative;
  for (double tol : {0.0025, 0.005, 0.01}) {
    p.tolerance = tol;
    rows.push_back(tree_row("relative " + std::to_string(tol).substr(0, 6), p, c, idx, ref));
  }
  print_table("Hernquist N = 1e5, eps = 0.01 a, isolated, vs direct summation on 2000 particles",
              rows, true);
  const Row& r = find(rows, "theta 0.8 quadrupole");
  EXPECT_LT(r.err.median, 2.5e-3);
  EXPECT_LT(r.err.p99, 1e-2);
  EXPECT_LT(r.err.pot_median, 2.5e-3);
}

namespace {

struct Lambs {
  Cloud c;
  Result iso, per;  // reference accelerations (pot unused: NaN)
};

Lambs read_lambs() {
  const fs::path file = kData / "lambs30k/lambs30k.hdf5";
  const auto snap = multizoom::io::read_snapshot(file);
  Lambs l;
  l.c = cloud_of(snap.particles);
  const auto iso = read_doubles(file, "/PartType1/ReferenceAccelerationIsolated");
  const auto per = read_doubles(file, "/PartType1/ReferenceAccelerationPeriodic");
  const std::size_t n = l.c.size();
  EXPECT_EQ(n, 30000u);
  EXPECT_EQ(iso.size(), 3 * n);
  EXPECT_EQ(per.size(), 3 * n);
  for (Result* r : {&l.iso, &l.per}) {
    const auto& src = r == &l.iso ? iso : per;
    for (std::size_t i = 0; i < n; ++i) {
      r->ax.push_back(src[3 * i]);
      r->ay.push_back(src[3 * i + 1]);
      r->az.push_back(src[3 * i + 2]);
      r->pot.push_back(NAN);
    }
  }
  return l;
}

}  // namespace

// lambs30k isolated (unsoftened direct summation reference) on all 30000 particles. The issue
// sets no threshold for it. A clustered distribution without softening is harder than the
// Hernquist sphere: the worst relative errors are those of particles between clumps whose |a| is
// 1-5% of the median (their absolute errors are ordinary), so the 99th percentile exceeds the
// Hernquist threshold (measured 1.7% at theta = 0.8). Checked at theta = 0.8 with quadrupoles:
// median below 0.25% (the isolated acceptance threshold), and RMS and 99th percentile better than
// the plain Barnes-Hut quadrupole walk documented with the data set (RMS 1.0%, p99 3.4%).
TEST(TreeAccuracy, Lambs30kIsolated) {
  const Lambs l = read_lambs();
  const auto idx = sample(l.c.size(), l.c.size(), 0);
  const std::vector<Row> rows = geometric_rows(tree_params(1.0, 0.0, 0.8, true), l.c, idx, l.iso);
  print_table("lambs30k isolated, eps = 0, vs the reference accelerations (30000 particles)", rows,
              false);
  std::printf(
      "  plain Barnes-Hut at theta 0.8 (data set README): monopole RMS 2.9%% p99 9.2%%; quadrupole "
      "RMS 1.0%% p99 3.4%%\n");
  const Row& r = find(rows, "theta 0.8 quadrupole");
  EXPECT_LT(r.err.median, 2.5e-3);
  EXPECT_LT(r.err.rms, 1e-2);
  EXPECT_LT(r.err.p99, 3.4e-2);
}

// lambs30k periodic (Ewald reference) on all particles: the periodic thresholds (median 1%, 99th
// percentile 5% at theta = 0.8 with quadrupoles).
TEST(TreeAccuracy, Lambs30kPeriodic) {
  const Lambs l = read_lambs();
  const auto idx = sample(l.c.size(), l.c.size(), 0);
  std::vector<Row> rows = geometric_rows(tree_params(1.0, 0.0, 0.8, true, 1.0), l.c, idx, l.per);
  gr::Params p = tree_params(1.0, 0.0, 0.8, true, 1.0);
  p.opening = gr::Opening::Relative;
  p.tolerance = 0.005;
  rows.push_back(tree_row("relative 0.005", p, l.c, idx, l.per));
  print_table("lambs30k periodic, eps = 0, vs the reference Ewald accelerations (30000 particles)",
              rows, false);
  const Row& r = find(rows, "theta 0.8 quadrupole");
  EXPECT_LT(r.err.median, 1e-2);
  EXPECT_LT(r.err.p99, 5e-2);
}

// The GADGET-4 z = 0 box: 32768 particles, L = 20 Mpc/h, G = 43.0071, Plummer softening 0.025
// (GADGET's Plummer-equivalent value; both solvers here use the same Plummer kernel), against
// periodic direct summation on 300 random particles.
TEST(TreeAccuracy, Gadget4BoxZ0) {
  const fs::path file = kData / "gadget4-box/snap_N32_L20_z0.hdf5";
  auto snap = multizoom::io::read_snapshot(file);
  const double L = snap.info.box[0];
  ASSERT_DOUBLE_EQ(L, 20.0);
  multizoom::io::check_inside_box(snap.particles, snap.info.box, file.string());
  const Cloud c = cloud_of(snap.particles);
  ASSERT_EQ(c.size(), 32768u);
  const double G = 43.0071, eps = 0.025;
  const auto idx = sample(c.size(), 300, 4242);
  gr::Params p = tree_params(G, eps, 0.8, true, L);
  const Result ref = direct_on_subset(p, c, idx);
  std::vector<Row> rows = geometric_rows(p, c, idx, ref);
  // The relative criterion, tolerance 0.005: without previous accelerations (a geometric pass
  // first, as in a first step) and with them (the tree's own from the first call, as in later
  // steps: the interaction count is then that of the relative pass alone).
  p.opening = gr::Opening::Relative;
  p.tolerance = 0.005;
  Result first;
  rows.push_back(tree_row("relative 0.005 (no previous accel)", p, c, idx, ref, nullptr, &first));
  rows.push_back(tree_row("relative 0.005 (previous accel)", p, c, idx, ref, &first));
  p.quadrupole = false;
  rows.push_back(tree_row("relative 0.005 monopole (previous)", p, c, idx, ref, &first));
  // GADGET-4 softens with its cubic spline (Plummer-equivalent eps): the same cases with the
  // spline kernel in both the tree and the reference.
  gr::Params ps = tree_params(G, eps, 0.8, true, L);
  ps.spline = true;
  const Result ref_spline = direct_on_subset(ps, c, idx);
  rows.push_back(tree_row("spline: theta 0.8 quadrupole", ps, c, idx, ref_spline));
  ps.opening = gr::Opening::Relative;
  ps.tolerance = 0.005;
  Result first_spline;
  rows.push_back(tree_row("spline: relative 0.005 (no previous)", ps, c, idx, ref_spline, nullptr,
                          &first_spline));
  rows.push_back(
      tree_row("spline: relative 0.005 (previous)", ps, c, idx, ref_spline, &first_spline));
  print_table(
      "GADGET-4 z = 0 box (32768 particles, L = 20, eps = 0.025), periodic, vs periodic direct "
      "summation on 300 particles",
      rows, false);
  std::printf(
      "  GADGET-4 on this box: relative 0.005 median 0.29%% p99 0.76%%; theta 0.7 median 1.0%% "
      "p99 7.0%%\n");
  const Row& g = find(rows, "theta 0.8 quadrupole");
  EXPECT_LT(g.err.median, 1e-2);
  EXPECT_LT(g.err.p99, 5e-2);
  EXPECT_LT(find(rows, "spline: theta 0.8 quadrupole").err.median, 1e-2);
  EXPECT_LT(find(rows, "spline: theta 0.8 quadrupole").err.p99, 5e-2);
  for (const char* label :
       {"relative 0.005 (no previous accel)", "relative 0.005 (previous accel)",
        "spline: relative 0.005 (no previous)", "spline: relative 0.005 (previous)"}) {
    const Row& r = find(rows, label);
    EXPECT_LE(r.err.median, 2.9e-3) << label;
    EXPECT_LE(r.err.p99, 7.6e-3) << label;
  }
}
