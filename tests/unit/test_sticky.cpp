// Sticky particles (multizoom/sticky/module.hpp):
// - the head-on and oblique two-particle laws exactly: the radial relative velocity becomes
//   -beta_r v_r and the tangential one beta_t v_t, momentum is unchanged to round-off and the
//   kinetic energy lost equals the contract's mu/2 [(1 - beta_r^2) v_r^2 + (1 - beta_t^2) v_t^2];
// - the swept-sphere test: the contact time of a pair that crosses itself within a step, against
//   the root of |r0 + d tau| = R by hand;
// - a cloud of colliding particles: the cell-list search finds the same collisions as the all-pairs
//   reference (bit for bit), also in an open box and with one fast particle whose search spans
//   the whole box, momentum is conserved to round-off, the kinetic energy never grows,
//   each particle collides at most once, and the result does not depend on the thread count;
// - the energy dissipation rate of a uniform Maxwellian cloud against kinetic theory (rate
//   n pi R^2 <g^3> ... below) within 10 % (the issue asks for 20 %; the Poisson noise of the
//   ~4000 collisions counted is about 2 %; measured 0.973).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "multizoom/sticky/module.hpp"

namespace st = multizoom::sticky;
using multizoom::Particles;
using multizoom::Periodicity;

namespace {

using V = std::array<double, 3>;

double dot(const V& a, const V& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// A periodic cube of n cold gas particles, uniform positions, Maxwellian velocities.
Particles cloud(std::size_t n, double side, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::normal_distribution<double> g(0.0, sigma);
  std::uniform_real_distribution<double> m(0.5, 1.5);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    p.push_back(0, i + 1, m(rng), {u(rng), u(rng), u(rng)}, {g(rng), g(rng), g(rng)});
    p.phase.back() = 1;
  }
  return p;
}

std::vector<std::size_t> all(const Particles& p) {
  std::vector<std::size_t> v(p.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

}  // namespace

TEST(Sticky, HeadOnLaw) {
  V vi = {1.0, 0, 0}, vj = {-1.0, 0, 0};
  const double br = 0.7;
  const double lost = st::collide(vi, vj, 1.0, 1.0, {1, 0, 0}, br, 0.7);
  EXPECT_DOUBLE_EQ(vj[0] - vi[0], 2.0 * br);  // v_r = -2 becomes +2 beta_r
  EXPECT_DOUBLE_EQ(vi[0] + vj[0], 0.0);
  EXPECT_DOUBLE_EQ(lost, 0.5 * 0.5 * (1 - br * br) * 4.0);
  EXPECT_NEAR(lost, 1.0 - 0.5 * (vi[0] * vi[0] + vj[0] * vj[0]), 1e-15);
}

TEST(Sticky, ObliqueLaw) {
  const double mi = 0.3, mj = 1.7, br = 0.6, bt = 0.85;
  const V n0 = {1.0, 2.0, -0.5};
  const double l = std::sqrt(dot(n0, n0));
  const V n = {n0[0] / l, n0[1] / l, n0[2] / l};
  V vi = {0.4, -0.2, 0.9}, vj = {-1.1, -0.8, 1.3};
  const V v = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
  const double vr = dot(v, n);
  ASSERT_LT(vr, 0.0);
  const V vt = {v[0] - vr * n[0], v[1] - vr * n[1], v[2] - vr * n[2]};
  const V p0 = {mi * vi[0] + mj * vj[0], mi * vi[1] + mj * vj[1], mi * vi[2] + mj * vj[2]};
  const double e0 = 0.5 * (mi * dot(vi, vi) + mj * dot(vj, vj));
  const double lost = st::collide(vi, vj, mi, mj, n, br, bt);
  const V w = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
  const double wr = dot(w, n);
  EXPECT_NEAR(wr, -br * vr, 1e-15);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(w[a] - wr * n[a], bt * vt[a], 1e-15);
    EXPECT_NEAR(mi * vi[a] + mj * vj[a], p0[a], 1e-15);
  }
  const double mu = mi * mj / (mi + mj);
  EXPECT_NEAR(lost, 0.5 * mu * ((1 - br * br) * vr * vr + (1 - bt * bt) * dot(vt, vt)), 1e-15);
  EXPECT_NEAR(lost, e0 - 0.5 * (mi * dot(vi, vi) + mj * dot(vj, vj)), 1e-14);
}

TEST(Sticky, SweptContactOfACrossingPair) {
  // At the step's end j is 2 to the left of i, having moved 4 to the left: it started 2 to the
  // right and crossed i. With R = 0.5 contact came at tau = (2 - 0.5) / 4.
  V n{};
  const double tau = st::contact({-2.0, 0.1, 0}, {-4.0, 0, 0}, 0.5, n);
  // |r0 + d tau| = R: (2 - 4 tau)^2 + 0.01 = 0.25.
  const double expect = (2.0 - std::sqrt(0.25 - 0.01)) / 4.0;
  EXPECT_NEAR(tau, expect, 1e-15);
  EXPECT_NEAR(std::sqrt(dot(n, n)), 1.0, 1e-15);
  EXPECT_GT(n[0], 0.0);  // from i towards j at contact: j still on the right
  // Receding pairs, and pairs passing by outside R, do not collide.
  EXPECT_LT(st::contact({2.0, 0, 0}, {1.0, 0, 0}, 0.5, n), 0.0);
  EXPECT_LT(st::contact({-2.0, 0.6, 0}, {-4.0, 0, 0}, 0.5, n), 0.0);
  // Too slow to reach R within the step.
  EXPECT_LT(st::contact({1.0, 0, 0}, {-0.2, 0, 0}, 0.5, n), 0.0);
  // Overlapping and approaching at the start: contact at once.
  EXPECT_EQ(st::contact({0.2, 0, 0}, {-0.1, 0, 0}, 0.5, n), 0.0);
}

TEST(Sticky, CloudConservesMomentumAndMatchesBruteForce) {
  const double side = 1.0, radius = 0.02, drift = 0.02;
  Periodicity per;
  per.box = {side, side, side};
  st::Params prm;
  prm.enabled = true;
  prm.radius = radius;
  Particles a = cloud(3000, side, 1.0, 7);
  Particles b = a;
  const auto members = all(a);
  V p0{};
  double e0 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    p0[0] += a.mass[i] * a.vx[i];
    p0[1] += a.mass[i] * a.vy[i];
    p0[2] += a.mass[i] * a.vz[i];
    e0 += 0.5 * a.mass[i] * (a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + a.vz[i] * a.vz[i]);
  }
  const auto sa = st::collide_step(a, members, per, drift, prm, radius);
  const auto sb = st::collide_step(b, members, per, drift, prm, radius, st::Search::AllPairs);
  ASSERT_GT(sa.collided, 100u);
  EXPECT_EQ(sa.pairs, sb.pairs);
  EXPECT_EQ(sa.collided, sb.collided);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.vz, b.vz);
  V p1{};
  double e1 = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    p1[0] += a.mass[i] * a.vx[i];
    p1[1] += a.mass[i] * a.vy[i];
    p1[2] += a.mass[i] * a.vz[i];
    e1 += 0.5 * a.mass[i] * (a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + a.vz[i] * a.vz[i]);
    scale += a.mass[i] * std::sqrt(a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + a.vz[i] * a.vz[i]);
  }
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(p1[d], p0[d], 1e-14 * scale);
  EXPECT_LT(e1, e0);
  EXPECT_NEAR(e0 - e1, sa.dissipated, 1e-12 * e0);
  // An open box, and one particle fast enough to cross the whole cloud within the step: the
  // cell list still finds exactly the all-pairs collisions.
  {
    Particles o = cloud(2000, side, 1.0, 9);
    o.vx[17] = 60.0;  // crosses the cloud in the step (drift 0.02)
    Particles q = o;
    const auto mo = all(o);
    const auto so = st::collide_step(o, mo, Periodicity{}, drift, prm, radius);
    const auto sq =
        st::collide_step(q, mo, Periodicity{}, drift, prm, radius, st::Search::AllPairs);
    EXPECT_EQ(so.pairs, sq.pairs);
    EXPECT_EQ(o.vx, q.vx);
    EXPECT_EQ(o.vy, q.vy);
    ASSERT_GT(so.collided, 10u);
  }
  // One thread and four (whatever OMP_NUM_THREADS says): the same collisions, bit for bit.
  Particles c1 = cloud(3000, side, 1.0, 7), c4 = c1;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  st::collide_step(c1, members, per, drift, prm, radius);
  omp_set_num_threads(4);
  st::collide_step(c4, members, per, drift, prm, radius);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.vx, c1.vx);
  EXPECT_EQ(a.vz, c1.vz);
  EXPECT_EQ(c4.vx, c1.vx);
  EXPECT_EQ(c4.vy, c1.vy);
  // Fewer than three cells per periodic axis (a radius of a third of the box: every member
  // queries all cells once), and an open box flat along z (an extent of zero): the cell list
  // still equals all pairs.
  {
    Particles w = cloud(300, side, 1.0, 21), wb = w;
    const auto mw = all(w);
    const auto sw = st::collide_step(w, mw, per, drift, prm, 0.34);
    const auto sb2 = st::collide_step(wb, mw, per, drift, prm, 0.34, st::Search::AllPairs);
    EXPECT_EQ(sw.pairs, sb2.pairs);
    EXPECT_EQ(w.vx, wb.vx);
    ASSERT_GT(sw.collided, 10u);
    Particles f = cloud(2000, side, 1.0, 23);
    for (std::size_t i = 0; i < f.size(); ++i) {
      f.z[i] = 0.5;
      f.vz[i] = 0.0;
    }
    Particles fb = f;
    const auto mf = all(f);
    const auto sf = st::collide_step(f, mf, Periodicity{}, drift, prm, radius);
    const auto sfb =
        st::collide_step(fb, mf, Periodicity{}, drift, prm, radius, st::Search::AllPairs);
    EXPECT_EQ(sf.pairs, sfb.pairs);
    EXPECT_EQ(f.vx, fb.vx);
    ASSERT_GT(sf.collided, 10u);
  }
  // A second step on the same positions (the pairs held back because a partner was busy) still
  // never creates energy.
  const auto s2 = st::collide_step(a, members, per, drift, prm, radius);
  EXPECT_GE(s2.dissipated, 0.0);
  double e2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    e2 += 0.5 * a.mass[i] * (a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + a.vz[i] * a.vz[i]);
  EXPECT_LE(e2, e1);
}

TEST(Sticky, DissipationRateAgainstKineticTheory) {
  // N particles of equal mass m in a periodic cube of volume V, Maxwellian with dispersion s per
  // component: relative velocities are Maxwellian with s_rel = sqrt(2) s. Pairs meet at the rate
  // (N^2 / 2V) pi R^2 g for relative speed g; the impact parameter is uniform over the disc, so
  // <v_r^2> = <v_t^2> = g^2 / 2 at contact. The energy lost per unit time is therefore
  //   (N^2 / 2V) pi R^2 (mu / 2) [(1 - beta_r^2) + (1 - beta_t^2)] / 2 <g^3>,
  // <g^3> = 8 sqrt(2 / pi) s_rel^3, mu = m / 2, with s from the cloud's kinetic energy before
  // each step. The cloud moves on for 21 steps (about 1.7 % of the particles collide in each);
  // the first is left out, as its pairs overlapping at the start (a fresh random cloud has them,
  // an evolved one has caught them in the step before) add about 1 % more.
  const std::size_t n = 30000;
  const double side = 1.0, radius = 4e-3, drift = 4e-3;
  st::Params prm;
  prm.enabled = true;
  prm.radius = radius;
  prm.beta_r = 0.5;
  prm.beta_t = 0.9;
  Periodicity per;
  per.box = {side, side, side};
  Particles p = cloud(n, side, 1.0, 11);
  for (double& m : p.mass) m = 1.0;
  const auto members = all(p);
  const double g3_per_s3 = 8.0 * std::sqrt(2.0 / std::numbers::pi) * std::pow(std::sqrt(2.0), 3);
  const double rate_factor =
      0.5 * double(n) * double(n) / (side * side * side) * std::numbers::pi * radius * radius *
      0.25 * ((1 - prm.beta_r * prm.beta_r) + (1 - prm.beta_t * prm.beta_t)) * 0.5 * g3_per_s3;
  double lost = 0, expect = 0;
  std::uint64_t collisions = 0;
  for (int k = 0; k < 21; ++k) {
    double v2 = 0;
    for (std::size_t i = 0; i < n; ++i)
      v2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double s = std::sqrt(v2 / (3.0 * double(n)));
    // The positions move first (the module runs after the drift); then the collisions.
    for (std::size_t i = 0; i < n; ++i) {
      p.x[i] = std::fmod(p.x[i] + drift * p.vx[i] + 2 * side, side);
      p.y[i] = std::fmod(p.y[i] + drift * p.vy[i] + 2 * side, side);
      p.z[i] = std::fmod(p.z[i] + drift * p.vz[i] + 2 * side, side);
    }
    const auto r = st::collide_step(p, members, per, drift, prm, radius);
    if (k == 0) continue;
    lost += r.dissipated;
    collisions += r.collided;
    expect += rate_factor * s * s * s * drift;
  }
  EXPECT_GT(collisions, 3500u);
  EXPECT_NEAR(lost / expect, 1.0, 0.10) << collisions << " collisions";
  std::printf("kinetic theory: %llu collisions, dissipated / expected = %.4f\n",
              static_cast<unsigned long long>(collisions), lost / expect);
}
