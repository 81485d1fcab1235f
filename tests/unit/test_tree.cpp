// Unit tests of the tree solver (multizoom::gravity::TreeSolver) against direct summation
// (DirectSummation, double precision, tested on its own in test_gravity and test_ewald): accuracy
// on several distributions, isolated and periodic, how the error follows the opening angle and the
// relative criterion, separate targets, determinism across calls and thread counts, momentum, and
// the degenerate inputs (no sources, one particle, two particles, coincident particles).
//
// Accuracy thresholds are those of the issue (theta = 0.8 with quadrupoles: median relative
// acceleration error below 0.25%, 99th percentile below 1%; periodic: median below 1%, 99th
// percentile below 5%); measured values are printed. Errors are measured on a random subset of
// the particles against DirectSummation on that subset, so that each test takes a few seconds at
// most. Periodic tests use the default 64-interval Ewald table, cached under $MULTIZOOM_CACHE
// (set by ctest to a folder of the build tree; the first run computes it in a few seconds).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <cstring>
#include <limits>

#include "multizoom/core/error.hpp"
#include "multizoom/gravity/ewald.hpp"
#include "tree_test_common.hpp"

namespace gr = multizoom::gravity;
using namespace treetest;

namespace {

constexpr std::size_t kN = 20000;       // particles of the accuracy tests
constexpr std::size_t kTargets = 2000;  // of which this many are checked against direct summation

struct Case {
  Errors err;
  double interactions = 0;  // per target
};

// Tree self-gravity of `c` with `p`, errors against direct summation on kTargets random particles.
Case measure(const gr::Params& p, const Cloud& c, const std::vector<std::size_t>& idx,
             const Result& ref) {
  gr::TreeSolver tree(p);
  const Result r = self_gravity(tree, c);
  const auto& st = tree.stats();
  Case out;
  out.err = errors(r, idx, ref);
  out.interactions = double(st.cell_interactions + st.particle_interactions) / double(c.size());
  return out;
}

void print(const char* what, const Case& k) {
  std::printf(
      "  %-44s median %.3e  p99 %.3e  max %.3e  pot median %.3e  interactions/particle %.0f\n",
      what, k.err.median, k.err.p99, k.err.max, k.err.pot_median, k.interactions);
}

// The acceptance check of one isolated distribution at theta = 0.8 with quadrupoles, and the
// monopole-only tree at theta = 0.5.
void check_isolated(const char* name, const Cloud& c, double eps) {
  const gr::Params pq = tree_params(1.0, eps, 0.8, true);
  const auto idx = sample(c.size(), kTargets, 7);
  const Result ref = direct_on_subset(pq, c, idx);
  const Case q = measure(pq, c, idx, ref);
  const Case m = measure(tree_params(1.0, eps, 0.5, false), c, idx, ref);
  std::printf("%s (N = %zu, eps = %g):\n", name, c.size(), eps);
  print("theta 0.8, quadrupole", q);
  print("theta 0.5, monopole", m);
  // The acceptance thresholds for theta = 0.8 with quadrupoles.
  EXPECT_LT(q.err.median, 2.5e-3) << name;
  EXPECT_LT(q.err.p99, 1e-2) << name;
  EXPECT_LT(q.err.pot_median, 2.5e-3) << name;
  // Monopole only at theta = 0.5: the truncation error is O(theta^2) instead of O(theta^3) with a
  // larger constant, about as accurate as quadrupoles at 0.8 on these distributions; the bound is
  // the same pair of thresholds, doubled for the 99th percentile (measured: see the output).
  EXPECT_LT(m.err.median, 2.5e-3) << name;
  EXPECT_LT(m.err.p99, 2e-2) << name;
  EXPECT_LT(m.err.pot_median, 2.5e-3) << name;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Accuracy against direct summation, isolated.

TEST(TreeIsolated, PlummerSphere) {
  check_isolated("Plummer", plummer(kN, 11), 0.01);
}

TEST(TreeIsolated, UniformCube) {
  check_isolated("uniform cube", uniform_cube(kN, 12), 0.005);
}

TEST(TreeIsolated, HernquistSphere) {
  check_isolated("Hernquist", hernquist(kN, 1.0, 13), 0.01);
}

TEST(TreeIsolated, Clumps) {
  check_isolated("clumps", clumps(kN, 14), 0.002);
}

// The error must fall as the opening angle falls, on the same particles: theta 0.4 better than 0.8,
// 0.8 better than 1.0, for the median and the 99th percentile (with quadrupoles and without).
// Strict inequalities on a fixed sample: the expansion error grows like theta^3 (theta^2 for
// monopoles); measured ratios 0.8 / 0.4 of 5-10, 1.0 / 0.8 of 1.3-2.3 (the bounding-box distance
// and the safety sphere make the criterion stricter than s / d < theta, more so at large theta).
TEST(TreeIsolated, ErrorDecreasesWithOpeningAngle) {
  const Cloud c = hernquist(kN, 1.0, 21);
  const auto idx = sample(c.size(), kTargets, 3);
  const Result ref = direct_on_subset(tree_params(1.0, 0.01, 0.8, true), c, idx);
  for (bool quad : {true, false}) {
    const Case a = measure(tree_params(1.0, 0.01, 0.4, quad), c, idx, ref);
    const Case b = measure(tree_params(1.0, 0.01, 0.8, quad), c, idx, ref);
    const Case d = measure(tree_params(1.0, 0.01, 1.0, quad), c, idx, ref);
    std::printf("%s:\n", quad ? "quadrupole" : "monopole");
    print("theta 0.4", a);
    print("theta 0.8", b);
    print("theta 1.0", d);
    EXPECT_LT(a.err.median, b.err.median);
    EXPECT_LT(b.err.median, d.err.median);
    EXPECT_LT(a.err.p99, b.err.p99);
    EXPECT_LT(b.err.p99, d.err.p99);
    // Fewer interactions at larger angles (that is the point of opening fewer nodes).
    EXPECT_GT(a.interactions, b.interactions);
    EXPECT_GT(b.interactions, d.interactions);
  }
}

// At theta = 0.05 almost every node is opened: the tree sums nearly every pair, in single
// precision. The differences from the double-precision direct sum are then rounding errors of
// float sums: relative 1e-7 per term, growing like sqrt(number of terms) and amplified where the
// forces cancel (measured: median 1.4e-7, max 3.4e-6); bounds 1e-5 on the median and 1e-4 on the
// maximum. (One missed or doubled particle among 5000 shows as 2e-4 on average.)
TEST(TreeIsolated, TinyOpeningAngleEqualsDirect) {
  const Cloud c = plummer(5000, 5);
  const gr::Params p = tree_params(1.0, 0.01, 0.05, true);
  const auto idx = sample(c.size(), c.size(), 0);
  const Result ref = direct_on_subset(p, c, idx);
  const Case k = measure(p, c, idx, ref);
  print("Plummer N = 5000, theta 0.05", k);
  EXPECT_LT(k.err.median, 1e-5);
  EXPECT_LT(k.err.max, 1e-4);
  EXPECT_LT(k.err.pot_median, 1e-5);
  EXPECT_LT(k.err.pot_p99, 1e-4);
}

// The relative criterion (GADGET's): a smaller tolerance must give a smaller error. Without
// previous accelerations the solver first does a geometric pass; given previous accelerations
// (here the exact ones) it uses them directly and must reach the same accuracy class.
TEST(TreeIsolated, RelativeCriterionToleranceControlsTheError) {
  const Cloud c = hernquist(kN, 1.0, 31);
  const auto idx = sample(c.size(), kTargets, 4);
  gr::Params p = tree_params(1.0, 0.01, 0.8, true);
  const Result ref = direct_on_subset(p, c, idx);
  p.opening = gr::Opening::Relative;
  p.tolerance = 1e-3;
  const Case fine = measure(p, c, idx, ref);
  p.tolerance = 0.02;
  const Case coarse = measure(p, c, idx, ref);
  print("relative, tolerance 1e-3", fine);
  print("relative, tolerance 0.02", coarse);
  EXPECT_LT(fine.err.median, coarse.err.median);
  EXPECT_LT(fine.err.p99, coarse.err.p99);
  EXPECT_GT(fine.interactions, coarse.interactions);
  // The criterion bounds each node's force error by about tolerance * |a| (times the quadrupole
  // suppression); the total error stays well below the tolerance itself (measured 99th
  // percentiles 2.3e-4 and 2.2e-3).
  EXPECT_LT(fine.err.p99, 1e-3);
  EXPECT_LT(coarse.err.p99, 0.02);

  // With the previous accelerations given (the tree's own at tolerance 1e-3), one pass.
  p.tolerance = 1e-3;
  gr::TreeSolver tree(p);
  const Result first = self_gravity(tree, c);
  const Result again = self_gravity(tree, c, &first);
  const Errors e = errors(again, idx, ref);
  std::printf("  relative 1e-3 with previous accelerations: median %.3e p99 %.3e\n", e.median,
              e.p99);
  EXPECT_LT(e.p99, 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Accuracy against periodic direct summation (nearest image + tabulated Ewald correction).

namespace {

void check_periodic(const char* name, const Cloud& c, double eps, double median_bound,
                    double p99_bound) {
  const gr::Params p = tree_params(1.0, eps, 0.8, true, 1.0);
  const auto idx = sample(c.size(), 500, 9);
  const Result ref = direct_on_subset(p, c, idx);
  const Case k = measure(p, c, idx, ref);
  std::printf("%s (periodic, N = %zu, eps = %g):\n", name, c.size(), eps);
  print("theta 0.8, quadrupole", k);
  EXPECT_LT(k.err.median, median_bound) << name;
  EXPECT_LT(k.err.p99, p99_bound) << name;
}

}  // namespace

// The periodic acceptance: theta = 0.8 with quadrupoles, median below 1%, 99th percentile
// below 5%, on a clustered periodic distribution (clumps straddle the faces of the box).
TEST(TreePeriodic, ClusteredBox) {
  check_periodic("clumps", clumps(10000, 41, 1.0), 0.002, 1e-2, 5e-2);
}

// A uniform random box is the hard case for relative errors: the accelerations are only the
// Poisson fluctuations of the density (here |a| ~ 0.25 against ~1 at the edge of an isolated cube
// of the same particles), while every particle is surrounded by mass out to L/2 whose node errors
// add up. At theta = 0.8 the relative errors are therefore several times the thresholds
// (measured: median 2-3%, 99th percentile 15-20%) without anything being wrong; two checks instead:
//  - the absolute error of the periodic tree is that of an isolated tree walking the same
//    surroundings: the box replicated 3 x 3 x 3 times, errors on the central copy against direct
//    summation of the replicas (measured ratio of medians ~0.95; required: below 1.3, so the
//    images, the Ewald correction and the per-node image shifts add no error of their own);
//  - at theta = 0.5 the periodic thresholds hold (median below 1%, 99th below 5%).
TEST(TreePeriodic, UniformRandomBox) {
  const Cloud c = uniform_cube(5000, 42);
  const auto idx = sample(c.size(), 300, 9);
  auto abs_median = [](const Result& t, const std::vector<std::size_t>& at, const Result& ref) {
    std::vector<double> e;
    for (std::size_t k = 0; k < at.size(); ++k) {
      const std::size_t i = at[k];
      const double dx = t.ax[i] - ref.ax[k], dy = t.ay[i] - ref.ay[k], dz = t.az[i] - ref.az[k];
      e.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    return quantile(e, 0.5);
  };
  const gr::Params p = tree_params(1.0, 0.002, 0.8, true, 1.0);
  const Result ref = direct_on_subset(p, c, idx);
  const Case k = measure(p, c, idx, ref);
  gr::TreeSolver periodic(p);
  const double periodic_abs = abs_median(self_gravity(periodic, c), idx, ref);
  // The isolated walk of the replicated box.
  Cloud big;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int l = -1; l <= 1; ++l)
        for (std::size_t n = 0; n < c.size(); ++n)
          big.add(c.x[n] + i, c.y[n] + j, c.z[n] + l, c.m[n]);
  std::vector<std::size_t> central;
  for (std::size_t i : idx) central.push_back(13 * c.size() + i);  // copy (0, 0, 0)
  const gr::Params iso = tree_params(1.0, 0.002, 0.8, true);
  const Result big_ref = direct_on_subset(iso, big, central);
  gr::TreeSolver isolated(iso);
  const double isolated_abs = abs_median(self_gravity(isolated, big), central, big_ref);
  const Case half = measure(tree_params(1.0, 0.002, 0.5, true, 1.0), c, idx, ref);
  std::printf("uniform periodic box, N = 5000:\n");
  print("theta 0.8, quadrupole", k);
  print("theta 0.5, quadrupole", half);
  std::printf("  median |da| at theta 0.8: periodic %.3e, isolated 27 replicas %.3e\n",
              periodic_abs, isolated_abs);
  EXPECT_LT(periodic_abs, 1.3 * isolated_abs);
  EXPECT_LT(half.err.median, 1e-2);
  EXPECT_LT(half.err.p99, 5e-2);
}

// The periodic tree at a tiny opening angle against the periodic direct sum: what remains is the
// Ewald treatment. Direct summation interpolates the correction per pair; the tree sums it from
// the masses of the nodes of side L/8 (monopoles for the force: the second-moment term is kept for
// the potential only) at each group centre and expands it to first order across the group (groups
// at most L/32 wide), in single precision. Measured here: median 6e-6, 99th percentile 1e-3 (the
// tail: sparse particles with small |a| in groups near L/32 wide); bounds 1e-4 and 5e-3. A wrong
// image, sign or scale of the correction gives 1e-2 or more.
TEST(TreePeriodic, TinyOpeningAngleEqualsDirect) {
  const Cloud c = clumps(4000, 43, 1.0);
  const gr::Params p = tree_params(1.0, 0.002, 0.05, true, 1.0);
  const auto idx = sample(c.size(), 400, 1);
  const Result ref = direct_on_subset(p, c, idx);
  const Case k = measure(p, c, idx, ref);
  print("periodic clumps N = 4000, theta 0.05", k);
  EXPECT_LT(k.err.median, 1e-4);
  EXPECT_LT(k.err.p99, 5e-3);
}

// ---------------------------------------------------------------------------------------------
// Separate targets.

// Targets on a grid that extends beyond the sources (inside, at and outside their edge) and targets
// at a subset of the source positions (not flagged as the sources themselves: each then also meets
// its own source at distance 0, zero force, -G m / eps potential, as in direct summation) must get
// what direct summation gives, to the accuracy class of theta = 0.8.
TEST(TreeTargets, GridAndSubsetOfSourcesEqualDirect) {
  const Cloud c = plummer(10000, 51);
  const gr::Params p = tree_params(1.0, 0.01, 0.8, true);
  gr::TreeSolver tree(p);
  gr::DirectSummation direct(p);
  std::vector<double> gx, gy, gz;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 12; ++k) {
        gx.push_back(-3.0 + 6.0 * (i + 0.5) / 12);
        gy.push_back(-3.0 + 6.0 * (j + 0.5) / 12);
        gz.push_back(-3.0 + 6.0 * (k + 0.5) / 12);
      }
  std::vector<std::size_t> all(gx.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  {
    const Result t = run(tree, c, gx, gy, gz, false);
    const Result d = run(direct, c, gx, gy, gz, false);
    const Errors e = errors(t, all, d);
    std::printf("grid targets: median %.3e p99 %.3e max %.3e pot median %.3e\n", e.median, e.p99,
                e.max, e.pot_median);
    EXPECT_LT(e.median, 2.5e-3);
    EXPECT_LT(e.p99, 1e-2);
    EXPECT_LT(e.pot_median, 2.5e-3);
  }
  {
    const auto idx = sample(c.size(), 700, 2);
    std::vector<double> sx, sy, sz;
    for (std::size_t i : idx) {
      sx.push_back(c.x[i]);
      sy.push_back(c.y[i]);
      sz.push_back(c.z[i]);
    }
    std::vector<std::size_t> pos(idx.size());
    for (std::size_t k = 0; k < pos.size(); ++k) pos[k] = k;
    const Result t = run(tree, c, sx, sy, sz, false);
    const Result d = run(direct, c, sx, sy, sz, false);
    const Errors e = errors(t, pos, d);
    std::printf("subset targets: median %.3e p99 %.3e max %.3e pot median %.3e\n", e.median, e.p99,
                e.max, e.pot_median);
    EXPECT_LT(e.median, 2.5e-3);
    EXPECT_LT(e.p99, 1e-2);
    EXPECT_LT(e.pot_median, 2.5e-3);
  }
}

// Periodic targets at arbitrary points of the box (not particles) against periodic direct sums.
TEST(TreeTargets, PeriodicGridEqualsDirect) {
  const Cloud c = clumps(5000, 52, 1.0);
  const gr::Params p = tree_params(1.0, 0.002, 0.8, true, 1.0);
  gr::TreeSolver tree(p);
  gr::DirectSummation direct(p);
  std::vector<double> gx, gy, gz;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) {
        gx.push_back((i + 0.3) / 8);
        gy.push_back((j + 0.6) / 8);
        gz.push_back((k + 0.1) / 8);
      }
  std::vector<std::size_t> all(gx.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const Result t = run(tree, c, gx, gy, gz, false);
  const Result d = run(direct, c, gx, gy, gz, false);
  const Errors e = errors(t, all, d);
  std::printf("periodic grid targets: median %.3e p99 %.3e max %.3e\n", e.median, e.p99, e.max);
  EXPECT_LT(e.median, 1e-2);
  EXPECT_LT(e.p99, 5e-2);
}

// ---------------------------------------------------------------------------------------------
// Determinism.

namespace {

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_identical(const Result& a, const Result& b, const char* what) {
  EXPECT_TRUE(bitwise_equal(a.ax, b.ax)) << what;
  EXPECT_TRUE(bitwise_equal(a.ay, b.ay)) << what;
  EXPECT_TRUE(bitwise_equal(a.az, b.az)) << what;
  EXPECT_TRUE(bitwise_equal(a.pot, b.pot)) << what;
}

// Runs `p` on `c` with 1 thread, then 2 threads twice; all three must agree bitwise. The sum of a
// group is computed by one thread in a fixed order whatever the scheduling, and the tree build is
// deterministic, so this holds exactly. N is above the threshold at which the build goes parallel.
void check_deterministic(const gr::Params& p, const Cloud& c, const char* what) {
  const int saved = omp_get_max_threads();
  gr::TreeSolver tree(p);
  omp_set_num_threads(1);
  const Result one = self_gravity(tree, c);
  omp_set_num_threads(2);
  const Result two = self_gravity(tree, c);
  const Result again = self_gravity(tree, c);
  omp_set_num_threads(saved);
  expect_identical(one, two, what);
  expect_identical(two, again, what);
}

}  // namespace

TEST(TreeDeterminism, IdenticalAcrossCallsAndThreadCounts) {
  const Cloud c = clumps(9000, 61);  // above kParallelThreshold (8192): the build is threaded
  check_deterministic(tree_params(1.0, 0.002, 0.8, true), c, "isolated quadrupole");
  check_deterministic(tree_params(1.0, 0.002, 0.6, false), c, "isolated monopole");
  gr::Params rel = tree_params(1.0, 0.002, 0.8, true);
  rel.opening = gr::Opening::Relative;
  check_deterministic(rel, c, "relative criterion");
  check_deterministic(tree_params(1.0, 0.002, 0.8, true, 1.0), clumps(9000, 62, 1.0), "periodic");
}

// ---------------------------------------------------------------------------------------------
// Momentum.

// Direct summation conserves momentum to rounding (sum m a = 0); the tree does not: a node acts on
// a particle through its expansion but the particle acts on the node's members one by one. The
// net force is the mass-weighted sum of the force errors, which are partly coherent over a clump
// (measured: |sum m a| / sum m |a| = 7e-5 with quadrupoles, 4e-4 monopole only, against median
// errors of 1e-3 and 2e-3). The bound 1e-3, the size of the median error itself, is what an error
// of one sign in every particle would give: it catches a sign error or a lost term.
TEST(TreeMomentum, NetForceIsSmall) {
  for (bool quad : {true, false}) {
    const Cloud c = clumps(kN, 71);
    gr::TreeSolver tree(tree_params(1.0, 0.002, 0.8, quad));
    const Result r = self_gravity(tree, c);
    double px = 0, py = 0, pz = 0, scale = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      px += c.m[i] * r.ax[i];
      py += c.m[i] * r.ay[i];
      pz += c.m[i] * r.az[i];
      scale += c.m[i] * std::sqrt(r.ax[i] * r.ax[i] + r.ay[i] * r.ay[i] + r.az[i] * r.az[i]);
    }
    const double rel = std::sqrt(px * px + py * py + pz * pz) / scale;
    std::printf("%s: |sum m a| / sum m |a| = %.3e\n", quad ? "quadrupole" : "monopole", rel);
    EXPECT_LT(rel, 1e-3);
  }
}

// ---------------------------------------------------------------------------------------------
// Degenerate inputs.

TEST(TreeEdgeCases, NoSourcesGiveZero) {
  for (double box : {0.0, 1.0}) {
    gr::TreeSolver tree(tree_params(1.0, 0.01, 0.8, true, box));
    const Cloud none;
    const std::vector<double> tx{0.1, 0.5}, ty{0.2, 0.5}, tz{0.3, 0.5};
    const Result r = run(tree, none, tx, ty, tz, false);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(r.ax[i], 0.0);
      EXPECT_EQ(r.ay[i], 0.0);
      EXPECT_EQ(r.az[i], 0.0);
      EXPECT_EQ(r.pot[i], 0.0);
    }
    // No targets at all: nothing to do, nothing written.
    const Cloud one = uniform_cube(10, 1);
    const std::vector<double> empty;
    EXPECT_NO_THROW(run(tree, one, empty, empty, empty, false));
    EXPECT_NO_THROW(run(tree, none, empty, empty, empty, true));
  }
}

// One particle alone: no force. Isolated its potential is zero; in a periodic box it is a lattice
// of its images plus the uniform background, whose potential at the particle is G m xi / L with
// xi = 2.8372975 (ewald_self_potential, tested in test_ewald); the table holds it in single
// precision (1e-7 relative).
TEST(TreeEdgeCases, SingleParticle) {
  Cloud c;
  c.add(0.3, 0.6, 0.2, 2.0);
  {
    gr::TreeSolver tree(tree_params(3.0, 0.01, 0.8, true));
    const Result r = self_gravity(tree, c);
    EXPECT_EQ(r.ax[0], 0.0);
    EXPECT_EQ(r.ay[0], 0.0);
    EXPECT_EQ(r.az[0], 0.0);
    EXPECT_EQ(r.pot[0], 0.0);
  }
  {
    const double L = 2.0;
    gr::TreeSolver tree(tree_params(3.0, 0.01, 0.8, true, L));
    const Result r = self_gravity(tree, c);
    EXPECT_NEAR(r.ax[0], 0.0, 1e-6);
    EXPECT_NEAR(r.ay[0], 0.0, 1e-6);
    EXPECT_NEAR(r.az[0], 0.0, 1e-6);
    EXPECT_NEAR(r.pot[0], 3.0 * 2.0 * 2.8372975 / L, 1e-6 * 3.0 * 2.0 * 2.8372975 / L);
  }
}

// Two particles: Newton with Plummer softening, a_1 = G m_2 d / (d^2 + eps^2)^(3/2), equal and
// opposite momenta, potentials -G m_other / sqrt(d^2 + eps^2). The pair is summed particle by
// particle in single precision: relative 1e-6.
TEST(TreeEdgeCases, TwoParticlesAreNewtonian) {
  for (double eps : {0.0, 0.05}) {
    Cloud c;
    c.add(0.1, -0.2, 0.3, 1.5);
    c.add(0.4, 0.2, -0.9, 0.5);
    const double G = 2.0;
    gr::TreeSolver tree(tree_params(G, eps, 0.8, true));
    const Result r = self_gravity(tree, c);
    const double d[3] = {c.x[1] - c.x[0], c.y[1] - c.y[0], c.z[1] - c.z[0]};
    const double u = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + eps * eps;
    const double g = G / (u * std::sqrt(u));
    const double a0[3] = {g * c.m[1] * d[0], g * c.m[1] * d[1], g * c.m[1] * d[2]};
    const double amag = c.m[1] * g * std::sqrt(u - eps * eps);
    EXPECT_NEAR(r.ax[0], a0[0], 1e-6 * amag);
    EXPECT_NEAR(r.ay[0], a0[1], 1e-6 * amag);
    EXPECT_NEAR(r.az[0], a0[2], 1e-6 * amag);
    for (int k = 0; k < 3; ++k) {
      const double m0a0 = c.m[0] * (k == 0 ? r.ax[0] : k == 1 ? r.ay[0] : r.az[0]);
      const double m1a1 = c.m[1] * (k == 0 ? r.ax[1] : k == 1 ? r.ay[1] : r.az[1]);
      EXPECT_NEAR(m0a0 + m1a1, 0.0, 1e-6 * c.m[0] * amag);
    }
    EXPECT_NEAR(r.pot[0], -G * c.m[1] / std::sqrt(u), 1e-6 * G * c.m[1] / std::sqrt(u));
    EXPECT_NEAR(r.pot[1], -G * c.m[0] / std::sqrt(u), 1e-6 * G * c.m[0] / std::sqrt(u));
  }
}

// Two particles close together in a periodic box: Newton plus the images and background. Near
// a mass the correction is the field of the uniform negative background, f = +(4 pi / 3) G m r /
// L^3 (the images' field vanishes at first order by cubic symmetry; see test_ewald), so a_0 = G m d
// / d^3 - (4 pi / 3) G m d (d = x_1 - x_0): here 1e4 and 0.04. The pair is summed in single
// precision about the group centre (relative 2e-7 of 1e4, i.e. 2e-3); the bound 5e-3 is well below
// the correction itself, which must therefore be present with the right sign.
TEST(TreeEdgeCases, PeriodicClosePairIsNewtonPlusBackground) {
  Cloud c;
  c.add(0.5, 0.5, 0.5, 1.0);
  c.add(0.506, 0.492, 0.5, 1.0);  // d = 0.01
  gr::TreeSolver tree(tree_params(1.0, 0.0, 0.8, true, 1.0));
  const Result r = self_gravity(tree, c);
  const double d[3] = {0.006, -0.008, 0.0};
  const double g = 1.0 / 1e-6;  // 1 / |d|^3
  const double b = 4.0 * std::numbers::pi / 3.0;
  EXPECT_NEAR(r.ax[0], g * d[0] - b * d[0], 5e-3);
  EXPECT_NEAR(r.ay[0], g * d[1] - b * d[1], 5e-3);
  EXPECT_NEAR(r.az[0], 0.0, 5e-3);
  EXPECT_NEAR(r.ax[1], -g * d[0] + b * d[0], 5e-3);
  EXPECT_NEAR(r.ay[1], -g * d[1] + b * d[1], 5e-3);
  EXPECT_NEAR(r.az[1], 0.0, 5e-3);
}

// Many particles at one point (a leaf that cannot be split) and one elsewhere: the tree must
// terminate and give the Newtonian answer (the coincident ones have no force between them with
// eps > 0).
TEST(TreeEdgeCases, CoincidentParticles) {
  Cloud c;
  for (int i = 0; i < 40; ++i) c.add(0.25, 0.25, 0.25, 0.025);
  c.add(1.25, 0.25, 0.25, 1.0);
  gr::TreeSolver tree(tree_params(1.0, 0.01, 0.8, true));
  const Result r = self_gravity(tree, c);
  const double u = 1.0 + 1e-4, g = 1.0 / (u * std::sqrt(u));
  for (int i = 0; i < 40; ++i) {
    EXPECT_NEAR(r.ax[i], g, 1e-5);
    EXPECT_NEAR(r.ay[i], 0.0, 1e-6);
    EXPECT_NEAR(r.az[i], 0.0, 1e-6);
  }
  EXPECT_NEAR(r.ax[40], -g, 1e-5);  // total mass 1 at distance 1
}

// ---------------------------------------------------------------------------------------------
// Scale-free single precision (issue 14): the same Hernquist galaxy (2000 particles, a = 1, eps
// 0.02, theta 0.8) in idealised units (G = M = a = 1), in cgs units (1e11 Msun within 30 kpc,
// the kernels' raw numbers would overflow float: M = 2e44 g) and at tiny scales (1e-9, masses
// 1e-20). The kernels see positions and masses in the root cell's units, so the physical
// accelerations must agree to 1e-6 (float rounding of the same normalised numbers: identical but
// for 1-ulp differences of the scaled doubles); the cgs ones are also checked against direct
// summation in double precision (the tree's own error at theta 0.8: median below 1e-2).
namespace {

struct UnitSystem {
  const char* name;
  double L, M, G;  // length and mass of the idealised unit, and G, in the system
};

Result hernquist_in(const UnitSystem& u, const Cloud& c0, Cloud* out = nullptr) {
  Cloud c;
  for (std::size_t i = 0; i < c0.size(); ++i)
    c.add(c0.x[i] * u.L, c0.y[i] * u.L, c0.z[i] * u.L, c0.m[i] * u.M);
  gr::TreeSolver tree(tree_params(u.G, 0.02 * u.L, 0.8, true));
  Result r = self_gravity(tree, c);
  if (out) *out = c;
  return r;
}

}  // namespace

TEST(TreeScaleFree, SameAccelerationsInThreeUnitSystems) {
  const Cloud c0 = hernquist(2000, 1.0, 77);
  const double kpc = 3.0856775814913673e21, msun = 1.98841e33, G_cgs = 6.6743e-8;
  const UnitSystem unit{"idealised", 1.0, 1.0, 1.0};
  const UnitSystem cgs{"cgs", 30.0 * kpc / 10.0, 1e11 * msun, G_cgs};  // a = 3 kpc
  const UnitSystem tiny{"tiny", 1e-9, 1e-20, 1.0};
  const Result ref = hernquist_in(unit, c0);
  for (const UnitSystem& u : {cgs, tiny}) {
    Cloud c;
    const Result r = hernquist_in(u, c0, &c);
    const double ascale = u.G * u.M / (u.L * u.L), pscale = u.G * u.M / u.L;
    double worst = 0, worst_pot = 0;
    for (std::size_t i = 0; i < c0.size(); ++i) {
      const double dx = r.ax[i] / ascale - ref.ax[i], dy = r.ay[i] / ascale - ref.ay[i],
                   dz = r.az[i] / ascale - ref.az[i];
      const double a =
          std::sqrt(ref.ax[i] * ref.ax[i] + ref.ay[i] * ref.ay[i] + ref.az[i] * ref.az[i]);
      ASSERT_TRUE(std::isfinite(r.ax[i]) && std::isfinite(r.pot[i])) << u.name << " " << i;
      worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz) / a);
      worst_pot =
          std::max(worst_pot, std::abs(r.pot[i] / pscale - ref.pot[i]) / std::abs(ref.pot[i]));
    }
    std::printf(
        "%s units: largest relative difference from idealised units: acceleration %.2e, "
        "potential %.2e\n",
        u.name, worst, worst_pot);
    EXPECT_LT(worst, 1e-6) << u.name;
    EXPECT_LT(worst_pot, 1e-6) << u.name;
    if (u.name == cgs.name) {
      const auto idx = sample(c.size(), 200, 5);
      const Errors e =
          errors(r, idx, direct_on_subset(tree_params(u.G, 0.02 * u.L, 0.8, true), c, idx));
      std::printf("cgs units against direct summation: median %.2e, 99th percentile %.2e\n",
                  e.median, e.p99);
      EXPECT_LT(e.median, 1e-2);
    }
  }
}

// A particle far beyond the softening's single-precision range (one at 1e20 among others near
// 0.5, eps = 0.01): the tree refuses with an error naming the softening instead of NaNs.
TEST(TreeScaleFree, RefusesARangeBeyondSinglePrecision) {
  Cloud c = uniform_cube(100, 3);
  c.add(1e20, 0.5, 0.5, 0.01);
  gr::TreeSolver tree(tree_params(1.0, 0.01, 0.8, true));
  try {
    (void)self_gravity(tree, c);
    FAIL() << "no error";
  } catch (const multizoom::RunError& e) {
    EXPECT_NE(std::string(e.what()).find("gravity.softening"), std::string::npos) << e.what();
  }
}
