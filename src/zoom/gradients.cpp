#include "multizoom/zoom/gradients.hpp"

#include <algorithm>
#include <cmath>

#include "multizoom/octree/octree.hpp"

namespace multizoom::zoom {

namespace {

// Solves B x = g (3 x 3) by Cramer's rule; false when B is nearly singular.
bool solve3(const double B[3][3], const double g[3], double x[3]) {
  const double c00 = B[1][1] * B[2][2] - B[1][2] * B[2][1];
  const double c01 = B[1][2] * B[2][0] - B[1][0] * B[2][2];
  const double c02 = B[1][0] * B[2][1] - B[1][1] * B[2][0];
  const double det = B[0][0] * c00 + B[0][1] * c01 + B[0][2] * c02;
  double scale = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) scale = std::max(scale, std::abs(B[a][b]));
  if (!(std::abs(det) > 1e-6 * scale * scale * scale)) return false;
  const double inv[3][3] = {
      {c00, B[0][2] * B[2][1] - B[0][1] * B[2][2], B[0][1] * B[1][2] - B[0][2] * B[1][1]},
      {c01, B[0][0] * B[2][2] - B[0][2] * B[2][0], B[0][2] * B[1][0] - B[0][0] * B[1][2]},
      {c02, B[0][1] * B[2][0] - B[0][0] * B[2][1], B[0][0] * B[1][1] - B[0][1] * B[1][0]}};
  for (int a = 0; a < 3; ++a) x[a] = (inv[a][0] * g[0] + inv[a][1] * g[1] + inv[a][2] * g[2]) / det;
  return true;
}

}  // namespace

std::vector<double> sph_gradients(const Particles& p, const std::vector<std::size_t>& targets,
                                  const std::vector<std::size_t>& sources, const Periodicity& per,
                                  sph::KernelType kernel) {
  std::vector<double> out(6 * targets.size(), 0.0);
  if (targets.empty() || sources.empty()) return out;
  std::vector<double> sx(sources.size()), sy(sources.size()), sz(sources.size()),
      sm(sources.size(), 1.0);
  for (std::size_t k = 0; k < sources.size(); ++k) {
    sx[k] = p.x[sources[k]];
    sy[k] = p.y[sources[k]];
    sz[k] = p.z[sources[k]];
  }
  std::array<double, 3> lo{};
  double size = 0;
  bool periodic = per.box[0] > 0 || per.box[1] > 0 || per.box[2] > 0;
  if (periodic) {
    lo = {0, 0, 0};
    size = std::max({per.box[0], per.box[1], per.box[2]});
  } else {
    bounding_cube(sx.data(), sy.data(), sz.data(), sx.size(), lo, size);
  }
  Octree tree;
  build_octree(tree, sx.data(), sy.data(), sz.data(), sm.data(), sx.size(), lo, size, 8);
  const std::ptrdiff_t nt = static_cast<std::ptrdiff_t>(targets.size());
#pragma omp parallel
  {
    std::vector<std::uint32_t> stack;
#pragma omp for schedule(dynamic, 16)
    for (std::ptrdiff_t t = 0; t < nt; ++t) {
      const std::size_t i = targets[t];
      const double H = p.hsml[i];
      double B[3][3] = {}, gr[3] = {}, gu[3] = {};
      for_each_within(tree, per, p.x[i], p.y[i], p.z[i], H, stack, [&](std::uint32_t j, double r2) {
        const std::size_t s = sources[tree.index[j]];
        if (s == i || r2 <= 0) return;
        const double r = std::sqrt(r2);
        const double d[3] = {per.wrap(p.x[s] - p.x[i], 0), per.wrap(p.y[s] - p.y[i], 1),
                             per.wrap(p.z[s] - p.z[i], 2)};
        const double vol = p.rho[s] > 0 ? p.mass[s] / p.rho[s] : 0.0;
        // grad_i W = dW/dr (r_i - r_j) / r.
        const double f = vol * sph::kernel_dWdr(kernel, r, H) / r;
        for (int a = 0; a < 3; ++a) {
          const double w = -f * d[a];
          for (int b = 0; b < 3; ++b) B[a][b] += w * d[b];
          gr[a] += w * (p.rho[s] - p.rho[i]);
          gu[a] += w * (p.u[s] - p.u[i]);
        }
      });
      double* o = &out[6 * t];
      if (!solve3(B, gr, o)) {
        o[0] = gr[0];
        o[1] = gr[1];
        o[2] = gr[2];
      }
      if (!solve3(B, gu, o + 3)) {
        o[3] = gu[0];
        o[4] = gu[1];
        o[5] = gu[2];
      }
    }
  }
  return out;
}

}  // namespace multizoom::zoom
