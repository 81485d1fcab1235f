// Unit tests of the Ewald summation (multizoom/gravity/ewald.hpp) and of the periodic direct
// summation built on it, on configurations whose answers are known without Ewald's method:
// a lattice of equal masses is a single mass in a smaller box (zero force on its points, potentials
// and forces that follow by scaling), Poisson's equation with the mean density removed
// (div f = 4 pi everywhere away from the masses), the field near a mass (Newton plus the uniform
// negative background), symmetry, finite differences (f = -grad pot, J = grad f), the known
// self-potential constant, the trilinear interpolation error of the table, and its disk cache.
//
// Everything here is for a unit box, unit mass and G = 1 unless stated; ewald_exact(r) is the
// force on a target at displacement r from the mass.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <vector>

#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/ewald.hpp"

namespace gr = multizoom::gravity;
namespace fs = std::filesystem;
using V3 = std::array<double, 3>;

namespace {

constexpr double kXi = 2.8372975;  // lim (periodic potential + 1/r) of a unit mass, unit box
const double kPi = std::numbers::pi;

double wrap(double d) {
  return d - std::nearbyint(d);
}  // into [-1/2, 1/2]
V3 wrap(const V3& r) {
  return {wrap(r[0]), wrap(r[1]), wrap(r[2])};
}
double norm(const V3& r) {
  return std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
}

// J as a full matrix.
double J(const gr::EwaldValue& v, int a, int b) {
  static constexpr int idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  return v.J[idx[a][b]];
}

V3 random_point(std::mt19937_64& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ewald_exact on configurations with known answers.

// A 4^3 simple cubic lattice of unit masses in the unit box is one mass in a box of side b = 1/4.
// On a lattice point the force vanishes by symmetry; the potential there from the other 63 points
// plus the point's own images and background (the self-potential xi) is the self-potential of the
// smaller box, xi / b = 4 xi. Each evaluation leaves out terms of up to ~1.5e-11 (images beyond
// |n_i| = 2, wave vectors beyond |h|^2 = 10; measured at the faces of the domain, where several of
// these points lie), of the same sign at symmetric points: 63 of them, tolerance 1e-9.
TEST(EwaldExact, LatticeHasZeroForceAndScaledPotential) {
  const V3 centre{0.5, 0.5, 0.5};
  V3 f{};
  double pot = gr::ewald_self_potential();
  int count = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const V3 p{i / 4.0, j / 4.0, k / 4.0};
        if (p == centre) continue;
        const gr::EwaldValue v =
            gr::ewald_exact(wrap(V3{centre[0] - p[0], centre[1] - p[1], centre[2] - p[2]}));
        for (int a = 0; a < 3; ++a) f[a] += v.f[a];
        pot += v.pot;
        ++count;
      }
  ASSERT_EQ(count, 63);
  EXPECT_NEAR(f[0], 0.0, 1e-9);
  EXPECT_NEAR(f[1], 0.0, 1e-9);
  EXPECT_NEAR(f[2], 0.0, 1e-9);
  EXPECT_NEAR(pot, 4.0 * gr::ewald_self_potential(), 1e-9);
}

// Off the lattice points the same scaling holds: a 2^3 lattice of unit masses in the unit box is a
// single mass in a box of side 1/2, so at any point the summed field is pot_1(2r) * 2,
// f_1(2r) * 4 and J_1(2r) * 8. This relates the sum at different displacements (a wrong
// reciprocal-space term or background would break it), to 1e-10 relative.
TEST(EwaldExact, SubLatticeScaling) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const V3 x = random_point(rng, 0.5);
    gr::EwaldValue sum;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) {
          const gr::EwaldValue v =
              gr::ewald_exact(wrap(V3{x[0] - i / 2.0, x[1] - j / 2.0, x[2] - k / 2.0}));
          sum.pot += v.pot;
          for (int a = 0; a < 3; ++a) sum.f[a] += v.f[a];
          for (int a = 0; a < 6; ++a) sum.J[a] += v.J[a];
        }
    const gr::EwaldValue one = gr::ewald_exact(wrap(V3{2 * x[0], 2 * x[1], 2 * x[2]}));
    const double fs = norm(V3{one.f[0], one.f[1], one.f[2]}) * 4;
    EXPECT_NEAR(sum.pot, 2 * one.pot, 1e-10 * std::max(1.0, std::abs(one.pot)));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(sum.f[a], 4 * one.f[a], 1e-10 * std::max(1.0, fs));
    double js = 1;
    for (int a = 0; a < 6; ++a) js = std::max(js, 8 * std::abs(one.J[a]));
    for (int a = 0; a < 6; ++a) EXPECT_NEAR(sum.J[a], 8 * one.J[a], 1e-10 * js);
  }
}

// f(-r) = -f(r), pot and J even; the field is periodic across the faces (r and r - e_x are the
// same point of the periodic lattice; both lie in the domain [-1/2, 1/2]^3 when r_x = 1/2); cubic
// symmetry (a permutation of the axes permutes the components). Rounding only: 1e-12; across the
// faces the truncation of the sums (up to ~1.5e-11 per evaluation there) enters: 5e-11.
TEST(EwaldExact, SymmetriesAndPeriodicity) {
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 30; ++trial) {
    const V3 r = random_point(rng, 0.5);
    if (norm(r) < 0.05) continue;
    const gr::EwaldValue p = gr::ewald_exact(r);
    const gr::EwaldValue m = gr::ewald_exact({-r[0], -r[1], -r[2]});
    EXPECT_NEAR(m.pot, p.pot, 1e-12);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.f[a], -p.f[a], 1e-12 * (1 + std::abs(p.f[a])));
    for (int a = 0; a < 6; ++a) EXPECT_NEAR(m.J[a], p.J[a], 1e-12 * (1 + std::abs(p.J[a])));
    // Axes permuted (x, y, z) -> (y, z, x).
    const gr::EwaldValue q = gr::ewald_exact({r[1], r[2], r[0]});
    EXPECT_NEAR(q.pot, p.pot, 1e-12);
    EXPECT_NEAR(q.f[0], p.f[1], 1e-12 * (1 + std::abs(p.f[1])));
    EXPECT_NEAR(q.f[1], p.f[2], 1e-12 * (1 + std::abs(p.f[2])));
    EXPECT_NEAR(q.f[2], p.f[0], 1e-12 * (1 + std::abs(p.f[0])));
    EXPECT_NEAR(J(q, 0, 1), J(p, 1, 2), 1e-12 * (1 + std::abs(J(p, 1, 2))));
    // Periodic across the face x = +-1/2.
    const gr::EwaldValue a = gr::ewald_exact({0.5, r[1], r[2]});
    const gr::EwaldValue b = gr::ewald_exact({-0.5, r[1], r[2]});
    EXPECT_NEAR(a.pot, b.pot, 5e-11);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.f[k], b.f[k], 5e-11);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(a.J[k], b.J[k], 1e-10);
    // On the face the force normal to it vanishes (the mass and its image at -e_x are equidistant).
    EXPECT_NEAR(a.f[0], 0.0, 5e-11);
  }
}

// Poisson's equation with the mean density removed: away from the mass, div f = -lap pot =
// -4 pi (0 - 1) = 4 pi, i.e. trace J = 4 pi, for the full field and the correction alike (the
// Newtonian part subtracted by the correction is harmonic). Summation accuracy: 1e-9.
TEST(EwaldExact, PoissonEquationWithBackground) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const V3 r = random_point(rng, 0.5);
    if (norm(r) < 0.05) continue;
    const gr::EwaldValue e = gr::ewald_exact(r);
    const gr::EwaldValue c = gr::ewald_correction_exact(r);
    EXPECT_NEAR(e.J[0] + e.J[3] + e.J[5], 4 * kPi, 1e-9 * (1 + std::abs(e.J[0])));
    EXPECT_NEAR(c.J[0] + c.J[3] + c.J[5], 4 * kPi, 1e-9);
  }
  const gr::EwaldValue c0 = gr::ewald_correction_exact({0, 0, 0});
  EXPECT_NEAR(c0.J[0] + c0.J[3] + c0.J[5], 4 * kPi, 1e-9);
}

// Near the mass the field is Newton's plus the background's: by cubic symmetry the images add
// nothing at first order, so f = -r / r^3 + (4 pi / 3) r + O(r^3), and the relative deviation from
// Newton, |f + r / r^3| / (1 / r^2) = (4 pi / 3) r^3, goes to zero like r^3. The next term comes
// from the cubic (l = 4) harmonic of the images, relative 3.3 r^2 along the axes for the six
// nearest images alone (measured 1-4% at r = 0.1): tolerance 5 r^2 relative, plus 1e-6 for rounding
// (f + r / r^3 cancels 1e6 against 4e-3 at r = 1e-3). Potential: -1/r + xi - (2 pi / 3) r^2 +
// O(r^4), with |O(r^4)| < 5 r^4 by the same estimate (measured 2.3e-4 at r = 0.1).
TEST(EwaldExact, PairApproachesNewtonAtSmallSeparation) {
  std::mt19937_64 rng(8);
  const double xi = gr::ewald_self_potential();
  for (double len : {1e-1, 3e-2, 1e-2, 1e-3}) {
    for (int trial = 0; trial < 5; ++trial) {
      V3 r = random_point(rng, 1.0);
      const double s = len / norm(r);
      for (double& v : r) v *= s;
      const gr::EwaldValue e = gr::ewald_exact(r);
      const double r3 = len * len * len;
      V3 dev{};
      for (int a = 0; a < 3; ++a) dev[a] = e.f[a] + r[a] / r3;
      const double relative = norm(dev) * len * len;  // |f - Newton| / |Newton|
      const double tol = 5 * len * len + 1e-6;
      EXPECT_NEAR(relative / r3, 4 * kPi / 3, tol * 4 * kPi / 3) << len;
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(dev[a], 4 * kPi / 3 * r[a], tol * 4 * kPi / 3 * len) << len;
      EXPECT_NEAR(e.pot + 1 / len, xi - 2 * kPi / 3 * len * len, 5 * len * len * len * len + 1e-12)
          << len;
    }
  }
}

// The correction (field minus the Newtonian term of the nearest image) near r = 0, on both sides
// of the switch between the closed form and its series at alpha r = 1e-3 (r = 5e-4):
// pot = xi - (2 pi / 3) r^2 + O(r^4), f = (4 pi / 3) r + O(r^3), J = (4 pi / 3) I + O(r^2), the
// remainders bounded as in the previous test (5 r^4, 20 r^3, 60 r^2), plus rounding: 1e-11 (pot,
// f), 1e-8 (J, where the closed form cancels terms of 1e10 just above the switch).
TEST(EwaldExact, CorrectionNearTheOrigin) {
  std::mt19937_64 rng(9);
  const double xi = gr::ewald_self_potential();
  for (double len : {0.0, 1e-5, 1e-4, 3e-4, 4.9e-4, 5.1e-4, 1e-3, 3e-3}) {
    V3 r = random_point(rng, 1.0);
    const double s = len / norm(r);
    for (double& v : r) v *= s;
    const gr::EwaldValue c = gr::ewald_correction_exact(r);
    const double l2 = len * len;
    EXPECT_NEAR(c.pot, xi - 2 * kPi / 3 * l2, 5 * l2 * l2 + 1e-11) << "r = " << len;
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(c.f[a], 4 * kPi / 3 * r[a], 20 * l2 * len + 1e-11) << "r = " << len;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(J(c, a, b), a == b ? 4 * kPi / 3 : 0.0, 60 * l2 + 1e-8) << "r = " << len;
  }
}

// The self-potential constant of the simple cubic lattice with a neutralising background,
// 2.8372975 to the 8 digits quoted (e.g. Hernquist, Bouchet & Suto 1991), as the value of the
// correction at r = 0 and as the limit of the full potential plus 1/r (r = 1e-4: the r^2 term is
// 2e-8).
TEST(EwaldExact, SelfPotentialConstant) {
  EXPECT_NEAR(gr::ewald_self_potential(), kXi, 5e-8);
  const double r = 1e-4;
  EXPECT_NEAR(gr::ewald_exact({r, 0, 0}).pot + 1 / r, kXi, 1e-7);
}

// f = -grad pot and J = grad f by central differences (step 1e-5: truncation h^2 f''' / 6 and
// rounding 1e-16 |f| / h both below 1e-8 of the scale at |r| >= 0.15), for the full field and
// the correction; all nine components of J, so the test also checks that grad f is symmetric
// (the force is curl free). Tolerance 1e-6 of the local scale. The correction is also checked
// close to the origin (|r| = 1e-4 .. 1e-3), where its n = 0 term switches to a series at
// r = 5e-4, with steps that straddle the switch: step 1e-4 there and tolerance 1e-5 of the scale,
// because just above the switch the closed form -erf(x) + 2x exp(-x^2) / sqrt(pi) cancels to 1e-9
// and f carries rounding errors of ~5e-10 (2.5e-6 once divided by the step 2e-4).
TEST(EwaldExact, FiniteDifferences) {
  std::mt19937_64 rng(10);
  for (bool correction : {false, true}) {
    auto eval = [&](const V3& r) {
      return correction ? gr::ewald_correction_exact(r) : gr::ewald_exact(r);
    };
    auto check = [&](const V3& r, double h, double tol) {
      const gr::EwaldValue v = eval(r);
      double fscale = 1, jscale = 1;
      for (int a = 0; a < 3; ++a) fscale = std::max(fscale, std::abs(v.f[a]));
      for (int a = 0; a < 6; ++a) jscale = std::max(jscale, std::abs(v.J[a]));
      for (int b = 0; b < 3; ++b) {
        V3 rp = r, rm = r;
        rp[b] += h;
        rm[b] -= h;
        const gr::EwaldValue p = eval(rp), m = eval(rm);
        EXPECT_NEAR(-(p.pot - m.pot) / (2 * h), v.f[b], tol * fscale)
            << correction << " |r| = " << norm(r);
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR((p.f[a] - m.f[a]) / (2 * h), J(v, a, b), tol * jscale)
              << correction << " |r| = " << norm(r);
      }
    };
    for (int trial = 0; trial < 20; ++trial) {
      const V3 r = random_point(rng, 0.45);
      if (!correction && norm(r) < 0.15) continue;
      check(r, 1e-5, 1e-6);
    }
    if (correction)
      for (double len : {1e-4, 3e-4, 4.95e-4, 5e-4, 1e-3}) {
        V3 r = random_point(rng, 1.0);
        const double s = len / norm(r);
        for (double& v : r) v *= s;
        check(r, 1e-4, 1e-5);
      }
  }
}

// ---------------------------------------------------------------------------------------------
// The table.

namespace {

// Largest sum over axes of |second derivative| of each of the 10 tabulated quantities, over
// `points` random points of [-1/2, 1/2]^3 (second differences of the exact correction, step 1e-3).
std::array<double, 10> second_derivative_bound(int points) {
  std::mt19937_64 rng(11);
  std::array<double, 10> best{};
  auto pack = [](const gr::EwaldValue& v) {
    return std::array<double, 10>{v.pot,  v.f[0], v.f[1], v.f[2], v.J[0],
                                  v.J[1], v.J[2], v.J[3], v.J[4], v.J[5]};
  };
  const double d = 1e-3;
  for (int t = 0; t < points; ++t) {
    const V3 r = random_point(rng, 0.5 - d);
    const auto c = pack(gr::ewald_correction_exact(r));
    std::array<double, 10> sum{};
    for (int b = 0; b < 3; ++b) {
      V3 rp = r, rm = r;
      rp[b] += d;
      rm[b] -= d;
      const auto p = pack(gr::ewald_correction_exact(rp)), m = pack(gr::ewald_correction_exact(rm));
      for (int q = 0; q < 10; ++q) sum[q] += std::abs(p[q] - 2 * c[q] + m[q]) / (d * d);
    }
    for (int q = 0; q < 10; ++q) best[q] = std::max(best[q], sum[q]);
  }
  return best;
}

// Largest |table - exact| of each quantity over `points` random points of [-1/2, 1/2]^3 (all
// octants, so that the symmetry extension is exercised).
std::array<double, 10> table_error(const gr::EwaldTable& table, int points, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::array<double, 10> worst{};
  for (int t = 0; t < points; ++t) {
    const V3 r = random_point(rng, 0.5);
    const gr::EwaldValue a = table.correction(r), e = gr::ewald_correction_exact(r);
    const double d[10] = {a.pot - e.pot,   a.f[0] - e.f[0], a.f[1] - e.f[1], a.f[2] - e.f[2],
                          a.J[0] - e.J[0], a.J[1] - e.J[1], a.J[2] - e.J[2], a.J[3] - e.J[3],
                          a.J[4] - e.J[4], a.J[5] - e.J[5]};
    for (int q = 0; q < 10; ++q) worst[q] = std::max(worst[q], std::abs(d[q]));
  }
  return worst;
}

}  // namespace

// Trilinear interpolation on a grid of spacing h has error at most (h^2 / 8) sum_b |d^2 q / dx_b^2|
// (maximum over the cell); with n intervals on [0, 1/2], h = 1 / (2 n). The bound uses the largest
// second derivatives found at 400 random points; the table stores single precision (relative
// 6e-8 of values up to ~20: 2e-6 absolute added). The measured maximum error over 2000 random
// points must stay within the bound, and halving h must divide the error by about 4
// (second order; between 2.5 and 6 allows for where the maxima fall).
TEST(EwaldTable, InterpolationErrorWithinTrilinearBound) {
  const auto D = second_derivative_bound(400);
  const char* names[10] = {"pot", "fx", "fy", "fz", "Jxx", "Jxy", "Jxz", "Jyy", "Jyz", "Jzz"};
  std::array<double, 10> e16{}, e32{};
  for (int n : {16, 32}) {
    const gr::EwaldTable table(n, "");
    EXPECT_EQ(table.size(), n);
    const auto err = table_error(table, 2000, 12);
    const double h = 0.5 / n;
    for (int q = 0; q < 10; ++q) {
      const double bound = h * h / 8 * D[q] + 2e-6;
      std::printf("n = %d %-4s max error %.3e bound %.3e\n", n, names[q], err[q], bound);
      EXPECT_LE(err[q], bound) << names[q] << " n = " << n;
    }
    (n == 16 ? e16 : e32) = err;
  }
  for (int q = 0; q < 10; ++q) {
    EXPECT_GT(e16[q] / e32[q], 2.5) << names[q];
    EXPECT_LT(e16[q] / e32[q], 6.0) << names[q];
  }
}

// The production table (64 intervals, from the cache of the test environment or computed):
// the same bound; this is the accuracy that the periodic solvers rely on.
TEST(EwaldTable, DefaultTableAccuracy) {
  const auto D = second_derivative_bound(400);
  const gr::EwaldTable table;  // 64 intervals, default cache
  const auto err = table_error(table, 2000, 13);
  const double h = 0.5 / 64;
  for (int q = 0; q < 10; ++q) {
    std::printf("n = 64 quantity %d max error %.3e bound %.3e\n", q, err[q],
                h * h / 8 * D[q] + 2e-6);
    EXPECT_LE(err[q], h * h / 8 * D[q] + 2e-6) << q;
  }
  // Node values are the exact ones rounded to float.
  const gr::EwaldValue a = table.correction({0.25, 0.125, 0.0625}),
                       e = gr::ewald_correction_exact({0.25, 0.125, 0.0625});
  EXPECT_NEAR(a.pot, e.pot, 1e-6);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.f[k], e.f[k], 1e-6);
  EXPECT_NEAR(table.correction({0, 0, 0}).pot, kXi, 1e-6);
}

// The cache: a table written to a folder is loaded back identically; a damaged or truncated file
// is detected (spot check against the exact sum) and the table recomputed, never used.
TEST(EwaldTable, CacheRoundTripAndDamagedFile) {
  const fs::path dir = fs::temp_directory_path() / ("mz_ewald_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const gr::EwaldTable fresh(8, dir);
  const fs::path file = dir / "ewald_table_8.bin";
  ASSERT_TRUE(fs::exists(file));
  std::mt19937_64 rng(14);
  std::vector<V3> pts;
  for (int i = 0; i < 50; ++i) pts.push_back(random_point(rng, 0.5));
  auto same = [&](const gr::EwaldTable& t) {
    for (const V3& r : pts) {
      const gr::EwaldValue a = fresh.correction(r), b = t.correction(r);
      if (a.pot != b.pot || a.f != b.f || a.J != b.J) return false;
    }
    return true;
  };
  EXPECT_TRUE(same(gr::EwaldTable(8, dir)));
  // Overwrite the data (after the 16-byte magic and 4-byte size) with zeros.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(20);
    const std::vector<char> zeros(static_cast<std::size_t>(fs::file_size(file)) - 20, 0);
    f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  EXPECT_TRUE(same(gr::EwaldTable(8, dir)));
  fs::resize_file(file, 100);
  EXPECT_TRUE(same(gr::EwaldTable(8, dir)));
  // A table of another size does not take this file.
  const gr::EwaldTable other(4, dir);
  EXPECT_EQ(other.size(), 4);
  EXPECT_NEAR(other.correction({0, 0, 0}).pot, kXi, 1e-6);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Periodic direct summation against a brute sum of ewald_exact over every pair.

// N = 200 random particles, masses varying, box L = 2.5, G = 1.7, no softening. The brute sum is
// a_i = sum_j G m_j f(r_ij / L) / L^2 and pot_i = sum_j G m_j pot(r_ij / L) / L + G m_i xi / L
// (own images and background), from the full Ewald sum per pair. DirectSummation interpolates the
// correction from the 64-interval table, whose error per pair is at most the trilinear bound of
// the tests above (e_f per component, e_pot): each particle's error must stay below
// sqrt(3) e_f sum_j G m_j / L^2 and e_pot sum_j G m_j / L. In relative terms the force errors
// (measured: median 7e-6, max 6e-5) must stay below 2e-5 (median) and 2e-4 (all): the table's
// per-pair error (up to 4e-4 of G m / L^2) has random signs and is small next to the nearest
// neighbours' Newtonian pull. (The potential is biased: trilinear interpolation of a function with
// laplacian -4 pi overestimates it by (pi / 3) h^2 = 6e-5 G m / L per pair on average, which shifts
// every potential by about the same amount and no force.)
TEST(EwaldDirect, PeriodicDirectMatchesExactEwaldPairSum) {
  const double L = 2.5, G = 1.7;
  const std::size_t n = 200;
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(n), y(n), z(n), m(n);
  double mtot = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = L * u(rng);
    y[i] = L * u(rng);
    z[i] = L * u(rng);
    m[i] = 0.5 + u(rng);
    mtot += m[i];
  }
  gr::Params p;
  p.G = G;
  p.softening = 0.0;
  p.box = L;
  const gr::DirectSummation direct(p);
  std::vector<double> ax(n), ay(n), az(n), pot(n);
  direct.compute(
      {x.data(), y.data(), z.data(), m.data(), n},
      {x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data(), pot.data(), n, true});
  // Brute force, each pair once (f antisymmetric, pot even).
  std::vector<double> bx(n, 0), by(n, 0), bz(n, 0), bp(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    bp[i] += G * m[i] * kXi / L;
    for (std::size_t j = i + 1; j < n; ++j) {
      const V3 r = wrap(V3{(x[i] - x[j]) / L, (y[i] - y[j]) / L, (z[i] - z[j]) / L});
      const gr::EwaldValue e = gr::ewald_exact(r);  // on i from j
      const double sf = G / (L * L), sp = G / L;
      bx[i] += sf * m[j] * e.f[0];
      by[i] += sf * m[j] * e.f[1];
      bz[i] += sf * m[j] * e.f[2];
      bx[j] -= sf * m[i] * e.f[0];
      by[j] -= sf * m[i] * e.f[1];
      bz[j] -= sf * m[i] * e.f[2];
      bp[i] += sp * m[j] * e.pot;
      bp[j] += sp * m[i] * e.pot;
    }
  }
  const auto D = second_derivative_bound(400);
  const double h = 0.5 / 64;
  const double ef = h * h / 8 * std::max({D[1], D[2], D[3]}) + 2e-6, ep = h * h / 8 * D[0] + 2e-6;
  std::vector<double> rel;
  for (std::size_t i = 0; i < n; ++i) {
    const double da =
        std::sqrt((ax[i] - bx[i]) * (ax[i] - bx[i]) + (ay[i] - by[i]) * (ay[i] - by[i]) +
                  (az[i] - bz[i]) * (az[i] - bz[i]));
    EXPECT_LT(da, std::sqrt(3.0) * ef * G * mtot / (L * L)) << i;
    EXPECT_LT(std::abs(pot[i] - bp[i]), ep * G * mtot / L) << i;
    rel.push_back(da / std::sqrt(bx[i] * bx[i] + by[i] * by[i] + bz[i] * bz[i]));
  }
  std::sort(rel.begin(), rel.end());
  std::printf("periodic direct vs exact Ewald pair sum: median %.3e max %.3e\n", rel[n / 2],
              rel.back());
  EXPECT_LT(rel[n / 2], 2e-5);
  EXPECT_LT(rel.back(), 2e-4);
}
