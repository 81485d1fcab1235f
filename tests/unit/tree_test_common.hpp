#pragma once
// Shared by test_tree and test_tree_accuracy: particle distributions written for the tests, solver
// runs into plain arrays, and error statistics of one force set against a reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/gravity/tree.hpp"
#include "multizoom/ics/plummer.hpp"

namespace treetest {

namespace gr = multizoom::gravity;

struct Cloud {
  std::vector<double> x, y, z, m;
  std::size_t size() const { return x.size(); }
  void add(double px, double py, double pz, double pm) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    m.push_back(pm);
  }
  gr::Sources sources() const { return {x.data(), y.data(), z.data(), m.data(), x.size()}; }
};

struct Result {
  std::vector<double> ax, ay, az, pot;
  std::size_t size() const { return ax.size(); }
};

inline std::array<double, 3> isotropic(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double c = 2.0 * u(rng) - 1.0, s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const double ph = 2.0 * std::numbers::pi * u(rng);
  return {r * s * std::cos(ph), r * s * std::sin(ph), r * c};
}

/// Plummer sphere from the project's own sampler (Henon units: M = 1, a = 3 pi / 16).
inline Cloud plummer(std::size_t n, std::uint64_t seed) {
  multizoom::ics::PlummerParams p;
  p.n = n;
  p.scale_radius = 3.0 * std::numbers::pi / 16.0;
  p.seed = seed;
  const auto parts = multizoom::ics::make_plummer(p);
  Cloud c;
  for (std::size_t i = 0; i < parts.size(); ++i)
    c.add(parts.x[i], parts.y[i], parts.z[i], parts.mass[i]);
  return c;
}

/// Uniform random points in the cube [lo, lo + side)^3, masses varying by +-50% (total 1).
inline Cloud uniform_cube(std::size_t n, std::uint64_t seed, double side = 1.0, double lo = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i)
    c.add(lo + side * u(rng), lo + side * u(rng), lo + side * u(rng), (0.5 + u(rng)) / double(n));
  return c;
}

/// Hernquist (1990) sphere, M = 1, scale a: M(<r) = r^2 / (r + a)^2, inverted as
/// r = a sqrt(X) / (1 - sqrt(X)); truncated at rmax (X <= rmax^2 / (rmax + a)^2). Equal masses.
inline Cloud hernquist(std::size_t n, double a, std::uint64_t seed, double rmax = 100.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double xmax = rmax * rmax / ((rmax + a) * (rmax + a));
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::sqrt(xmax * u(rng));
    const auto p = isotropic(rng, a * s / (1.0 - s));
    c.add(p[0], p[1], p[2], 1.0 / double(n));
  }
  return c;
}

/// A few dense Plummer clumps of different sizes and masses inside [-1, 1]^3 plus a uniform
/// background holding 20% of the mass: strong density contrasts (1e5 and more) and many
/// interfaces between dense and sparse regions. With `box` > 0 the clumps are placed in [0, box)^3
/// and everything is wrapped periodically (clumps may straddle the faces).
inline Cloud clumps(std::size_t n, std::uint64_t seed, double box = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double span = box > 0 ? box : 2.0, lo = box > 0 ? 0.0 : -1.0;
  constexpr int kClumps = 6;
  double cx[kClumps], cy[kClumps], cz[kClumps], rs[kClumps], w[kClumps], wsum = 0;
  for (int k = 0; k < kClumps; ++k) {
    cx[k] = lo + span * u(rng);
    cy[k] = lo + span * u(rng);
    cz[k] = lo + span * u(rng);
    rs[k] = span * 0.004 * std::pow(10.0, 1.2 * u(rng));  // 0.004 .. 0.06 of the span
    w[k] = 0.3 + u(rng);
    wsum += w[k];
  }
  Cloud c;
  const double m = 1.0 / double(n);
  for (std::size_t i = 0; i < n; ++i) {
    double px, py, pz;
    if (u(rng) < 0.2) {
      px = lo + span * u(rng);
      py = lo + span * u(rng);
      pz = lo + span * u(rng);
    } else {
      double pick = u(rng) * wsum;
      int k = 0;
      while (k < kClumps - 1 && pick > w[k]) pick -= w[k++];
      // Plummer radius from the cumulative mass, truncated at 10 scale radii.
      const double xmax = 1000.0 / std::pow(101.0, 1.5);
      const double X = xmax * std::max(u(rng), 1e-12);
      const double r = rs[k] / std::sqrt(std::pow(X, -2.0 / 3.0) - 1.0);
      const auto d = isotropic(rng, r);
      px = cx[k] + d[0];
      py = cy[k] + d[1];
      pz = cz[k] + d[2];
    }
    if (box > 0) {
      px -= box * std::floor(px / box);
      py -= box * std::floor(py / box);
      pz -= box * std::floor(pz / box);
      // floor can return box itself for tiny negative values: keep [0, box).
      if (px >= box) px = 0;
      if (py >= box) py = 0;
      if (pz >= box) pz = 0;
    }
    c.add(px, py, pz, m);
  }
  return c;
}

/// Runs `s` with targets (tx, ty, tz); outputs start as garbage so that accumulation would show.
inline Result run(const gr::Solver& s, const Cloud& src, const std::vector<double>& tx,
                  const std::vector<double>& ty, const std::vector<double>& tz, bool same,
                  const Result* previous = nullptr) {
  Result r;
  const std::size_t n = tx.size();
  r.ax.assign(n, 1e30);
  r.ay.assign(n, 1e30);
  r.az.assign(n, 1e30);
  r.pot.assign(n, 1e30);
  if (previous) {
    r.ax = previous->ax;
    r.ay = previous->ay;
    r.az = previous->az;
  }
  gr::Targets t{tx.data(),   ty.data(),    tz.data(), r.ax.data(), r.ay.data(),
                r.az.data(), r.pot.data(), n,         same,        previous != nullptr};
  s.compute(src.sources(), t);
  return r;
}

inline Result self_gravity(const gr::Solver& s, const Cloud& c, const Result* previous = nullptr) {
  return run(s, c, c.x, c.y, c.z, true, previous);
}

/// `count` distinct random indices in [0, n) (all of them when count >= n), sorted.
inline std::vector<std::size_t> sample(std::size_t n, std::size_t count, std::uint64_t seed) {
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  if (count < n) {
    std::mt19937_64 rng(seed);
    for (std::size_t i = 0; i < count; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, n - 1);
      std::swap(idx[i], idx[pick(rng)]);
    }
    idx.resize(count);
    std::sort(idx.begin(), idx.end());
  }
  return idx;
}

/// The reference on a subset of the particles: DirectSummation with those particles as separate
/// targets. A target then also meets its own source at distance 0: with softening eps > 0 that adds
/// no force (the displacement is exactly zero) and -G m / eps to the potential, removed here.
/// (eps = 0 is not allowed here: the self pair would be 0/0.)
inline Result direct_on_subset(const gr::Params& p, const Cloud& c,
                               const std::vector<std::size_t>& idx) {
  gr::DirectSummation direct(p);
  std::vector<double> tx, ty, tz;
  for (std::size_t i : idx) {
    tx.push_back(c.x[i]);
    ty.push_back(c.y[i]);
    tz.push_back(c.z[i]);
  }
  Result r = run(direct, c, tx, ty, tz, false);
  for (std::size_t k = 0; k < idx.size(); ++k) r.pot[k] += p.G * c.m[idx[k]] / p.softening;
  return r;
}

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

struct Errors {
  double median = 0, p99 = 0, max = 0, rms = 0;  // relative acceleration error |da| / |a|
  double pot_median = 0, pot_p99 = 0;            // relative potential error |dphi| / |phi|
};

/// Errors of `test` on particles `idx` (test is indexed by particle, ref by position in idx).
inline Errors errors(const Result& test, const std::vector<std::size_t>& idx, const Result& ref) {
  std::vector<double> ea, ep;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t i = idx[k];
    const double dx = test.ax[i] - ref.ax[k], dy = test.ay[i] - ref.ay[k],
                 dz = test.az[i] - ref.az[k];
    const double a =
        std::sqrt(ref.ax[k] * ref.ax[k] + ref.ay[k] * ref.ay[k] + ref.az[k] * ref.az[k]);
    ea.push_back(std::sqrt(dx * dx + dy * dy + dz * dz) / a);
    ep.push_back(std::abs(test.pot[i] - ref.pot[k]) / std::abs(ref.pot[k]));
  }
  Errors e;
  e.median = quantile(ea, 0.5);
  e.p99 = quantile(ea, 0.99);
  e.max = ea.empty() ? NAN : *std::max_element(ea.begin(), ea.end());
  double sq = 0;
  for (double v : ea) sq += v * v;
  e.rms = ea.empty() ? NAN : std::sqrt(sq / double(ea.size()));
  e.pot_median = quantile(ep, 0.5);
  e.pot_p99 = quantile(ep, 0.99);
  return e;
}

inline gr::Params tree_params(double G, double eps, double theta, bool quad, double box = 0.0) {
  gr::Params p;
  p.G = G;
  p.softening = eps;
  p.opening_angle = theta;
  p.quadrupole = quad;
  p.box = box;
  return p;
}

}  // namespace treetest
