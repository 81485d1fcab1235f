#include "multizoom/gravity/direct.hpp"

#include <cmath>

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

}  // namespace

void DirectSummation::compute(const Sources& s, const Targets& t) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.n);
  const double eps2 = eps2_;
  const double G = G_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double xi = t.x[i], yi = t.y[i], zi = t.z[i];
    Sum a;
    if (t.same_as_sources) {
      // Skip the particle itself by splitting the source range around it.
      const Sum lo = sum_range(s, 0, static_cast<std::size_t>(i), xi, yi, zi, eps2);
      const Sum hi = sum_range(s, static_cast<std::size_t>(i) + 1, s.n, xi, yi, zi, eps2);
      a = {lo.ax + hi.ax, lo.ay + hi.ay, lo.az + hi.az, lo.pot + hi.pot};
    } else {
      a = sum_range(s, 0, s.n, xi, yi, zi, eps2);
    }
    t.ax[i] = G * a.ax;
    t.ay[i] = G * a.ay;
    t.az[i] = G * a.az;
    t.pot[i] = G * a.pot;
  }
}

std::unique_ptr<Solver> make_solver(const Params& p) { return std::make_unique<DirectSummation>(p); }

}  // namespace multizoom::gravity
