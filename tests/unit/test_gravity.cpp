// Unit tests of multizoom_gravity: direct summation with Plummer softening against Newton's law
// in closed form and against a brute-force reference written here, momentum conservation, separate
// target points, scalings, and the `gravity` configuration section.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/gravity.hpp"

namespace mz = multizoom;
namespace gr = multizoom::gravity;

namespace {

struct Cloud {
  std::vector<double> x, y, z, m;
  std::size_t size() const { return x.size(); }
  gr::Sources sources() const { return {x.data(), y.data(), z.data(), m.data(), x.size()}; }
};

struct Result {
  std::vector<double> ax, ay, az, pot;
};

Cloud random_cloud(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(u(rng));
    c.y.push_back(u(rng));
    c.z.push_back(0.3 * u(rng));  // a flattened cloud, so that the axes differ
    c.m.push_back(1.0 + 0.9 * u(rng));
  }
  return c;
}

gr::Params params(double G, double eps) {
  gr::Params p;
  p.G = G;
  p.softening = eps;
  return p;
}

// Runs the solver for target points (tx, ty, tz); outputs are first filled with garbage so that a
// solver that accumulates instead of overwriting fails.
Result compute(const gr::Solver& s, const Cloud& src, const std::vector<double>& tx,
               const std::vector<double>& ty, const std::vector<double>& tz, bool same) {
  Result r;
  const std::size_t n = tx.size();
  r.ax.assign(n, 99.0);
  r.ay.assign(n, 99.0);
  r.az.assign(n, 99.0);
  r.pot.assign(n, 99.0);
  gr::Targets t{tx.data(),   ty.data(),    tz.data(), r.ax.data(), r.ay.data(),
                r.az.data(), r.pot.data(), n,         same};
  s.compute(src.sources(), t);
  return r;
}

Result self_gravity(const gr::Solver& s, const Cloud& c) {
  return compute(s, c, c.x, c.y, c.z, true);
}

// Brute-force reference, written independently of the solver: for each target, the plain sum of
// G m_j (x_j - x_i) / (r^2 + eps^2)^(3/2) and -G m_j / sqrt(r^2 + eps^2) over the sources, skipping
// source `skip[i]` (or none when skip is empty). `scale` receives sum_j |a_ij|, the size of the
// terms whose rounding errors add up in any summation order.
Result reference(double G, double eps, const Cloud& src, const std::vector<double>& tx,
                 const std::vector<double>& ty, const std::vector<double>& tz,
                 const std::vector<long>& skip, std::vector<double>& scale) {
  Result r;
  const std::size_t n = tx.size();
  r.ax.assign(n, 0.0);
  r.ay.assign(n, 0.0);
  r.az.assign(n, 0.0);
  r.pot.assign(n, 0.0);
  scale.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < src.size(); ++j) {
      if (!skip.empty() && skip[i] == static_cast<long>(j)) continue;
      const double dx = src.x[j] - tx[i], dy = src.y[j] - ty[i], dz = src.z[j] - tz[i];
      const double s2 = dx * dx + dy * dy + dz * dz + eps * eps;
      const double f = G * src.m[j] / std::pow(s2, 1.5);
      r.ax[i] += f * dx;
      r.ay[i] += f * dy;
      r.az[i] += f * dz;
      r.pot[i] -= G * src.m[j] / std::sqrt(s2);
      scale[i] += f * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  return r;
}

std::vector<long> self_skip(std::size_t n) {
  std::vector<long> s(n);
  std::iota(s.begin(), s.end(), 0L);
  return s;
}

// |a - a_ref| <= tol * scale per component, |phi - phi_ref| <= tol |phi_ref| (all potential terms
// have the same sign, so |phi_ref| is the size of its terms).
void expect_close(const Result& got, const Result& want, const std::vector<double>& scale,
                  double tol) {
  ASSERT_EQ(got.ax.size(), want.ax.size());
  for (std::size_t i = 0; i < got.ax.size(); ++i) {
    ASSERT_NEAR(got.ax[i], want.ax[i], tol * scale[i]) << i;
    ASSERT_NEAR(got.ay[i], want.ay[i], tol * scale[i]) << i;
    ASSERT_NEAR(got.az[i], want.az[i], tol * scale[i]) << i;
    ASSERT_NEAR(got.pot[i], want.pot[i], tol * std::abs(want.pot[i])) << i;
  }
}

}  // namespace

TEST(Direct, TwoBodiesMatchSoftenedNewton) {
  // m1 = 2 at the origin, m2 = 3 at (1, 2, 2) (r = 3), eps = 0.5, G = 1.7. Plummer softening:
  //   a_1 = G m2 d / (r^2 + eps^2)^(3/2),  phi_1 = -G m2 / sqrt(r^2 + eps^2),  d = x2 - x1,
  // and the mirror for particle 2. Tolerance 1e-14 relative: a handful of roundings of 1.1e-16.
  const double G = 1.7, eps = 0.5, s2 = 9.0 + 0.25;
  const Cloud c{{0, 1}, {0, 2}, {0, 2}, {2, 3}};
  const gr::DirectSummation solver(params(G, eps));
  const Result r = self_gravity(solver, c);
  const double f = G / (s2 * std::sqrt(s2));
  const double want_a1[3] = {3 * f * 1, 3 * f * 2, 3 * f * 2};
  const double want_a2[3] = {-2 * f * 1, -2 * f * 2, -2 * f * 2};
  const double tol = 1e-14;
  EXPECT_NEAR(r.ax[0], want_a1[0], tol * std::abs(want_a1[0]));
  EXPECT_NEAR(r.ay[0], want_a1[1], tol * std::abs(want_a1[1]));
  EXPECT_NEAR(r.az[0], want_a1[2], tol * std::abs(want_a1[2]));
  EXPECT_NEAR(r.ax[1], want_a2[0], tol * std::abs(want_a2[0]));
  EXPECT_NEAR(r.ay[1], want_a2[1], tol * std::abs(want_a2[1]));
  EXPECT_NEAR(r.az[1], want_a2[2], tol * std::abs(want_a2[2]));
  EXPECT_NEAR(r.pot[0], -G * 3 / std::sqrt(s2), tol * G * 3 / std::sqrt(s2));
  EXPECT_NEAR(r.pot[1], -G * 2 / std::sqrt(s2), tol * G * 2 / std::sqrt(s2));
}

TEST(Direct, TwoBodiesWithoutSofteningAreNewtonian) {
  // eps = 0: |a_1| = G m2 / r^2 = 1 * 3 / 9 along (1, 2, 2) / 3; phi_1 = -G m2 / r = -1.
  const Cloud c{{0, 1}, {0, 2}, {0, 2}, {2, 3}};
  const gr::DirectSummation solver(params(1.0, 0.0));
  const Result r = self_gravity(solver, c);
  EXPECT_NEAR(r.ax[0], 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(r.ay[0], 2.0 / 9.0, 1e-15);
  EXPECT_NEAR(r.az[0], 2.0 / 9.0, 1e-15);
  EXPECT_NEAR(r.pot[0], -1.0, 1e-15);
  EXPECT_NEAR(r.ax[1], -2.0 / 27.0, 1e-15);
  EXPECT_NEAR(r.pot[1], -2.0 / 3.0, 1e-15);
}

TEST(Direct, SymmetricCubeGivesZeroForceAtTheCentre) {
  // Eight masses m on the corners (+-1, +-1, +-1), a target at the centre: a = 0 by symmetry and
  // phi = -8 G m / sqrt(3 + eps^2). The cancelling terms are equal in magnitude, so a vanishes to
  // rounding of the terms (1e-15 of G m / 3).
  Cloud c;
  for (int i = 0; i < 8; ++i) {
    c.x.push_back(i & 1 ? 1 : -1);
    c.y.push_back(i & 2 ? 1 : -1);
    c.z.push_back(i & 4 ? 1 : -1);
    c.m.push_back(0.75);
  }
  const double G = 2.0, eps = 0.1;
  const gr::DirectSummation solver(params(G, eps));
  const Result r = compute(solver, c, {0.0}, {0.0}, {0.0}, false);
  EXPECT_NEAR(r.ax[0], 0.0, 1e-15);
  EXPECT_NEAR(r.ay[0], 0.0, 1e-15);
  EXPECT_NEAR(r.az[0], 0.0, 1e-15);
  const double want = -8 * G * 0.75 / std::sqrt(3.0 + eps * eps);
  EXPECT_NEAR(r.pot[0], want, 1e-14 * std::abs(want));
  // On the x axis at (2, 0, 0): a points to -x, y and z cancel; compare with the 8-term sum in
  // closed form (4 corners at distance^2 = 1 + 2 = 3 from it along x-offset 1, 4 at 9 + 2 = 11).
  const Result q = compute(solver, c, {2.0}, {0.0}, {0.0}, false);
  const double near2 = 3 + eps * eps, far2 = 11 + eps * eps;
  const double ax = -4 * G * 0.75 * (1.0 / std::pow(near2, 1.5) + 3.0 / std::pow(far2, 1.5));
  EXPECT_NEAR(q.ax[0], ax, 1e-14 * std::abs(ax));
  EXPECT_NEAR(q.ay[0], 0.0, 1e-15);
  EXPECT_NEAR(q.az[0], 0.0, 1e-15);
}

TEST(Direct, MatchesBruteForceReference) {
  // Tolerance 1e-12 of sum_j |a_ij|: the solver and the reference sum the same N = 300 terms in
  // different orders (SIMD lanes vs. serial) with different formulas (rinv^3 vs. pow(s2, -1.5)),
  // each term within a few ulp, so the difference is bounded by ~N ulp of the term sizes (3e-14).
  const Cloud c = random_cloud(300, 11);
  for (double eps : {0.0, 1e-3, 0.05}) {
    const double G = 0.7;
    const gr::DirectSummation solver(params(G, eps));
    std::vector<double> scale;
    const Result want = reference(G, eps, c, c.x, c.y, c.z, self_skip(c.size()), scale);
    expect_close(self_gravity(solver, c), want, scale, 1e-12);
  }
}

TEST(Direct, SelfGravityOfParticlesMatchesReference) {
  const Cloud c = random_cloud(200, 12);
  mz::Particles p;
  for (std::size_t i = 0; i < c.size(); ++i)
    p.push_back(1, i + 1, c.m[i], {c.x[i], c.y[i], c.z[i]}, {0, 0, 0});
  const gr::DirectSummation solver(params(1.3, 0.01));
  EXPECT_EQ(solver.name(), "direct");
  gr::compute_self_gravity(solver, p);
  std::vector<double> scale;
  const Result want = reference(1.3, 0.01, c, c.x, c.y, c.z, self_skip(c.size()), scale);
  expect_close({p.ax, p.ay, p.az, p.pot}, want, scale, 1e-12);
  gr::clear_gravity(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.ax[i], 0.0);
    ASSERT_EQ(p.ay[i], 0.0);
    ASSERT_EQ(p.az[i], 0.0);
    ASSERT_EQ(p.pot[i], 0.0);
  }
  EXPECT_EQ(p.x[0], c.x[0]);  // positions untouched
}

TEST(Direct, NewtonsThirdLaw) {
  // sum_i m_i a_i = 0: each pair's forces are computed from exactly negated separations, so only
  // the rounding of the per-target sums remains: ~N ulp of sum_i m_i |a_i| (N = 400: 1e-13).
  const Cloud c = random_cloud(400, 13);
  const gr::DirectSummation solver(params(1.0, 1e-3));
  const Result r = self_gravity(solver, c);
  double f[3] = {0, 0, 0}, fabs_sum = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    f[0] += c.m[i] * r.ax[i];
    f[1] += c.m[i] * r.ay[i];
    f[2] += c.m[i] * r.az[i];
    fabs_sum += c.m[i] * std::sqrt(r.ax[i] * r.ax[i] + r.ay[i] * r.ay[i] + r.az[i] * r.az[i]);
  }
  ASSERT_GT(fabs_sum, 0.0);
  EXPECT_LT(std::abs(f[0]), 1e-12 * fabs_sum);
  EXPECT_LT(std::abs(f[1]), 1e-12 * fabs_sum);
  EXPECT_LT(std::abs(f[2]), 1e-12 * fabs_sum);
}

TEST(Direct, PotentialEnergyEqualsPairSum) {
  // 1/2 sum_i m_i phi_i = -G sum_{i<j} m_i m_j / sqrt(r_ij^2 + eps^2) (each pair counted once).
  // Same-sign terms: 1e-13 relative covers the rounding of two sums of ~N^2/2 = 45000 terms.
  const Cloud c = random_cloud(300, 14);
  const double G = 2.0, eps = 0.02;
  const gr::DirectSummation solver(params(G, eps));
  const Result r = self_gravity(solver, c);
  double w_solver = 0, w_pairs = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    w_solver += 0.5 * c.m[i] * r.pot[i];
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      const double dx = c.x[i] - c.x[j], dy = c.y[i] - c.y[j], dz = c.z[i] - c.z[j];
      w_pairs -= G * c.m[i] * c.m[j] / std::sqrt(dx * dx + dy * dy + dz * dz + eps * eps);
    }
  }
  EXPECT_NEAR(w_solver, w_pairs, 1e-13 * std::abs(w_pairs));
}

TEST(Direct, SeparateTargetsOnParticlesEqualSelfGravityPlusSelfTerm) {
  // Targets placed exactly on particles k, with same_as_sources = false, also receive particle k's
  // own term: zero force (zero separation) and a potential -G m_k / eps. Everything else is the
  // same sum in a different order: tolerance 1e-12 of the term sizes, as above.
  const Cloud c = random_cloud(250, 15);
  const double G = 1.1, eps = 0.03;
  const gr::DirectSummation solver(params(G, eps));
  const Result self = self_gravity(solver, c);
  std::vector<double> scale;
  (void)reference(G, eps, c, c.x, c.y, c.z, self_skip(c.size()), scale);
  const std::vector<std::size_t> ks = {0, 1, 17, 124, 249};
  std::vector<double> tx, ty, tz;
  for (auto k : ks) {
    tx.push_back(c.x[k]);
    ty.push_back(c.y[k]);
    tz.push_back(c.z[k]);
  }
  const Result t = compute(solver, c, tx, ty, tz, false);
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const std::size_t k = ks[i];
    EXPECT_NEAR(t.ax[i], self.ax[k], 1e-12 * scale[k]) << k;
    EXPECT_NEAR(t.ay[i], self.ay[k], 1e-12 * scale[k]) << k;
    EXPECT_NEAR(t.az[i], self.az[k], 1e-12 * scale[k]) << k;
    const double want = self.pot[k] - G * c.m[k] / eps;
    EXPECT_NEAR(t.pot[i], want, 1e-12 * std::abs(want)) << k;
  }
}

TEST(Direct, SeparateTargetsAndSubsetOfSources) {
  // The zoom use: sources are part of the particles, targets are arbitrary points (a grid here).
  const Cloud all = random_cloud(300, 16);
  Cloud src;
  for (std::size_t i = 0; i < all.size(); i += 2) {
    src.x.push_back(all.x[i]);
    src.y.push_back(all.y[i]);
    src.z.push_back(all.z[i]);
    src.m.push_back(all.m[i]);
  }
  std::vector<double> tx, ty, tz;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) {
        tx.push_back(-1.2 + 0.6 * i);
        ty.push_back(-1.2 + 0.6 * j);
        tz.push_back(-0.5 + 0.33 * k);
      }
  const double G = 0.9, eps = 0.01;
  const gr::DirectSummation solver(params(G, eps));
  std::vector<double> scale;
  const Result want = reference(G, eps, src, tx, ty, tz, {}, scale);
  expect_close(compute(solver, src, tx, ty, tz, false), want, scale, 1e-12);
}

TEST(Direct, ScalesWithGMassAndLength) {
  const Cloud c = random_cloud(150, 17);
  const double eps = 0.02;
  const gr::DirectSummation g1(params(1.0, eps));
  const Result r1 = self_gravity(g1, c);
  // G multiplies the sum once: G = 3.7 gives 3.7 times the G = 1 result (to rounding: 4 ulp).
  const Result r37 = self_gravity(gr::DirectSummation(params(3.7, eps)), c);
  // Doubling every mass doubles everything (a power of two: exact).
  Cloud heavy = c;
  for (auto& m : heavy.m) m *= 2;
  const Result rm = self_gravity(g1, heavy);
  // Scaling lengths and eps by 2 divides a by 4 and phi by 2 (powers of two: exact).
  Cloud big = c;
  for (auto* v : {&big.x, &big.y, &big.z})
    for (auto& x : *v) x *= 2;
  const Result rl = self_gravity(gr::DirectSummation(params(1.0, 2 * eps)), big);
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_DOUBLE_EQ(r37.ax[i], 3.7 * r1.ax[i]);
    ASSERT_DOUBLE_EQ(r37.az[i], 3.7 * r1.az[i]);
    ASSERT_DOUBLE_EQ(r37.pot[i], 3.7 * r1.pot[i]);
    ASSERT_DOUBLE_EQ(rm.ay[i], 2 * r1.ay[i]);
    ASSERT_DOUBLE_EQ(rm.pot[i], 2 * r1.pot[i]);
    ASSERT_DOUBLE_EQ(rl.ax[i], r1.ax[i] / 4);
    ASSERT_DOUBLE_EQ(rl.ay[i], r1.ay[i] / 4);
    ASSERT_DOUBLE_EQ(rl.pot[i], r1.pot[i] / 2);
  }
}

TEST(Direct, DeterministicAndOverwritesOutputs) {
  const Cloud c = random_cloud(100, 18);
  const gr::DirectSummation solver(params(1.0, 0.01));
  const Result a = self_gravity(solver, c);
  const Result b = self_gravity(solver, c);  // outputs prefilled with 99 again
  EXPECT_EQ(a.ax, b.ax);
  EXPECT_EQ(a.pot, b.pot);
  // No sources: zero acceleration and potential (overwritten, not left at 99).
  const Result z = compute(solver, Cloud{}, {0.5, 1.0}, {0.0, 0.0}, {0.0, 0.0}, false);
  EXPECT_EQ(z.ax, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(z.pot, (std::vector<double>{0.0, 0.0}));
  // A single particle feels nothing from itself.
  const Cloud one{{0.3}, {0.1}, {0.2}, {5.0}};
  const Result s = self_gravity(gr::DirectSummation(params(1.0, 0.0)), one);
  EXPECT_EQ(s.ax[0], 0.0);
  EXPECT_EQ(s.pot[0], 0.0);
  // No targets: nothing happens.
  EXPECT_NO_THROW(compute(solver, c, {}, {}, {}, false));
}

// ---------------------------------------------------------------------------------------------
// The `gravity` section

namespace {
gr::Params parse_gravity(const std::string& yaml, double G = 2.0) {
  mz::config::Schema s;
  s.add(gr::schema());
  const YAML::Node v = mz::config::validate(s, YAML::Load(yaml), "g.yaml");
  return gr::parse(v["gravity"], G, "g.yaml");
}
}  // namespace

TEST(GravityParams, DefaultsAndValues) {
  const gr::Params p = parse_gravity("gravity: {softening: 0.1}", 43007.1);
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.G, 43007.1);
  EXPECT_EQ(p.softening, 0.1);
  EXPECT_EQ(p.opening_angle, 0.8);
  EXPECT_TRUE(p.quadrupole);
  const gr::Params q =
      parse_gravity("gravity: {softening: 0, opening_angle: 0.5, quadrupole: false}");
  EXPECT_EQ(q.softening, 0.0);
  EXPECT_EQ(q.opening_angle, 0.5);
  EXPECT_FALSE(q.quadrupole);
}

TEST(GravityParams, SofteningRequiredOnlyWhenEnabled) {
  try {
    parse_gravity("gravity: {}");
    FAIL() << "expected InputError";
  } catch (const mz::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("g.yaml: gravity.softening"), std::string::npos)
        << e.what();
  }
  const gr::Params p = parse_gravity("gravity: {enabled: false}");
  EXPECT_FALSE(p.enabled);
  EXPECT_THROW(parse_gravity("gravity: {softening: 0.1, opening_angle: 0}"), mz::InputError);
  EXPECT_THROW(parse_gravity("gravity: {softening: .nan}"), mz::InputError);
}
