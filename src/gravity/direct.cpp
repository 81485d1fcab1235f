#include "multizoom/gravity/direct.hpp"

#include <algorithm>
#include <cmath>

#include "multizoom/gravity/tree.hpp"
#include "softening.hpp"

namespace multizoom::gravity {

namespace {

struct Sum {
  double ax = 0, ay = 0, az = 0, pot = 0;
};

// Sums sources [begin, end) on one point. The loop has no branches so that it vectorises; with
// eps = 0 a coincident source must be excluded by the caller's index range.
inline Sum sum_range(const Sources& s, std::size_t begin, std::size_t end, double xi, double yi,
                     double zi, double eps2) {
  double ax = 0, ay = 0, az = 0, pot = 0;
  const double* __restrict sx = s.x;
  const double* __restrict sy = s.y;
  const double* __restrict sz = s.z;
  const double* __restrict sm = s.m;
#pragma omp simd reduction(+ : ax, ay, az, pot)
  for (std::size_t j = begin; j < end; ++j) {
    const double dx = sx[j] - xi;
    const double dy = sy[j] - yi;
    const double dz = sz[j] - zi;
    const double r2 = dx * dx + dy * dy + dz * dz + eps2;
    const double rinv = 1.0 / std::sqrt(r2);
    const double mr = sm[j] * rinv;
    const double mr3 = mr * rinv * rinv;
    ax += mr3 * dx;
    ay += mr3 * dy;
    az += mr3 * dz;
    pot -= mr;
  }
  return {ax, ay, az, pot};
}

// Spline-softened version of sum_range (branches inside: the reference, not the fast path).
inline Sum sum_range_spline(const Sources& s, std::size_t begin, std::size_t end, double xi,
                            double yi, double zi, double hinv) {
  Sum a;
  for (std::size_t j = begin; j < end; ++j) {
    const double dx = s.x[j] - xi, dy = s.y[j] - yi, dz = s.z[j] - zi;
    double f, w;
    spline_pair(dx * dx + dy * dy + dz * dz, hinv, f, w);
    a.ax += s.m[j] * f * dx;
    a.ay += s.m[j] * f * dy;
    a.az += s.m[j] * f * dz;
    a.pot += s.m[j] * w;
  }
  return a;
}

}  // namespace

DirectSummation::DirectSummation(const Params& p)
    : G_(p.G),
      eps2_(p.softening * p.softening),
      hinv_(p.spline && p.softening > 0 ? 1.0 / (kSplineFactor * p.softening) : 0.0),
      box_(p.box) {
  // The reference keeps the finest table whatever the tree uses (accuracy over speed).
  if (box_ > 0) ewald_ = std::make_shared<EwaldTable>(std::max(p.ewald_table, 64));
}

void DirectSummation::compute_periodic(const Sources& s, const Targets& t) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.n);
  const double L = box_, invL = 1.0 / box_;
  const double self_pot = ewald_self_potential() * invL;  // exact value at r = 0
#pragma omp parallel for schedule(dynamic, 16)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double ax = 0, ay = 0, az = 0, pot = 0;
    for (std::size_t j = 0; j < s.n; ++j) {
      if (t.same_as_sources && j == static_cast<std::size_t>(i)) {
        pot += s.m[j] * self_pot;
        continue;
      }
      double d[3] = {t.x[i] - s.x[j], t.y[i] - s.y[j], t.z[i] - s.z[j]};  // target - source
      for (double& v : d) v -= L * std::nearbyint(v * invL);
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      double f, w;
      if (hinv_ > 0) {
        spline_pair(r2, hinv_, f, w);
      } else {
        const double rinv = 1.0 / std::sqrt(r2 + eps2_);
        f = rinv * rinv * rinv;
        w = -rinv;
      }
      const EwaldValue c = ewald_->correction({d[0] * invL, d[1] * invL, d[2] * invL});
      ax += -s.m[j] * f * d[0] + s.m[j] * c.f[0] * invL * invL;
      ay += -s.m[j] * f * d[1] + s.m[j] * c.f[1] * invL * invL;
      az += -s.m[j] * f * d[2] + s.m[j] * c.f[2] * invL * invL;
      pot += s.m[j] * w + s.m[j] * c.pot * invL;
    }
    t.ax[i] = G_ * ax;
    t.ay[i] = G_ * ay;
    t.az[i] = G_ * az;
    t.pot[i] = G_ * pot;
  }
}

void DirectSummation::compute(const Sources& s, const Targets& t) const {
  if (box_ > 0) {
    compute_periodic(s, t);
    return;
  }
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.n);
  const double eps2 = eps2_;
  const double hinv = hinv_;
  const double G = G_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double xi = t.x[i], yi = t.y[i], zi = t.z[i];
    Sum a;
    auto range = [&](std::size_t b, std::size_t e) {
      return hinv > 0 ? sum_range_spline(s, b, e, xi, yi, zi, hinv)
                      : sum_range(s, b, e, xi, yi, zi, eps2);
    };
    if (t.same_as_sources) {
      // Skip the particle itself by splitting the source range around it.
      const Sum lo = range(0, static_cast<std::size_t>(i));
      const Sum hi = range(static_cast<std::size_t>(i) + 1, s.n);
      a = {lo.ax + hi.ax, lo.ay + hi.ay, lo.az + hi.az, lo.pot + hi.pot};
    } else {
      a = range(0, s.n);
    }
    t.ax[i] = G * a.ax;
    t.ay[i] = G * a.ay;
    t.az[i] = G * a.az;
    t.pot[i] = G * a.pot;
  }
}

std::unique_ptr<Solver> make_solver(const Params& p) {
  if (p.method == "direct") return std::make_unique<DirectSummation>(p);
  return std::make_unique<TreeSolver>(p);
}

}  // namespace multizoom::gravity
