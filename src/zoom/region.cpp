#include "multizoom/zoom/region.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace multizoom::zoom {

double Region::distance(double x, double y, double z) const {
  const double p[3] = {x, y, z};
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({lo[d] - p[d], 0.0, p[d] - (lo[d] + size)});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

std::array<double, 3> node_position(const Region& r, int n, int i, int j, int k) {
  const double h = r.size / (n - 1);
  return {r.lo[0] + i * h, r.lo[1] + j * h, r.lo[2] + k * h};
}

void interpolate_add(const float* field, int n, const Region& r, double x, double y, double z,
                     double w, double out[3]) {
  const double p[3] = {x, y, z};
  int i0[3];
  double f[3];
  for (int d = 0; d < 3; ++d) {
    const double s = std::clamp((p[d] - r.lo[d]) / r.size * (n - 1), 0.0, double(n - 1));
    i0[d] = std::min(static_cast<int>(s), n - 2);
    f[d] = s - i0[d];
  }
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double wt = w * (a ? f[0] : 1 - f[0]) * (b ? f[1] : 1 - f[1]) * (c ? f[2] : 1 - f[2]);
        const std::size_t node =
            (static_cast<std::size_t>(i0[0] + a) * n + (i0[1] + b)) * n + (i0[2] + c);
        out[0] += wt * field[3 * node];
        out[1] += wt * field[3 * node + 1];
        out[2] += wt * field[3 * node + 2];
      }
}

namespace {

// Lagrange weights on the axis: first node `first` and up to 4 weights for the coordinate s (in
// node units, 0 <= s <= n - 1). Cubic through i0 - 1 .. i0 + 2 inside, quadratic at the faces.
int lagrange_weights(double s, int n, double wts[4]) {
  const int i0 = std::min(static_cast<int>(s), n - 2);
  int first, order;
  if (n < 3) {
    first = i0;
    order = 2;
  } else if (n >= 4 && i0 >= 1 && i0 + 2 <= n - 1) {
    first = i0 - 1;
    order = 4;
  } else {
    first = i0 >= 1 ? std::min(i0 - 1, n - 3) : 0;
    order = 3;
  }
  for (int a = 0; a < 4; ++a) wts[a] = 0;
  for (int a = 0; a < order; ++a) {
    double w = 1;
    for (int b = 0; b < order; ++b)
      if (b != a) w *= (s - (first + b)) / static_cast<double>(a - b);
    wts[a] = w;
  }
  return first;
}

}  // namespace

void interpolate_cubic_add(const float* field, int n, const Region& r, double x, double y, double z,
                           double w, double out[3]) {
  const double p[3] = {x, y, z};
  int first[3];
  double wt[3][4];
  for (int d = 0; d < 3; ++d) {
    const double s = std::clamp((p[d] - r.lo[d]) / r.size * (n - 1), 0.0, double(n - 1));
    first[d] = lagrange_weights(s, n, wt[d]);
  }
  for (int a = 0; a < 4; ++a) {
    if (wt[0][a] == 0) continue;
    for (int b = 0; b < 4; ++b) {
      if (wt[1][b] == 0) continue;
      const double wab = w * wt[0][a] * wt[1][b];
      const std::size_t row = (static_cast<std::size_t>(first[0] + a) * n + (first[1] + b)) * n;
      for (int c = 0; c < 4; ++c) {
        if (wt[2][c] == 0) continue;
        const double ww = wab * wt[2][c];
        const std::size_t node = row + first[2] + c;
        out[0] += ww * field[3 * node];
        out[1] += ww * field[3 * node + 1];
        out[2] += ww * field[3 * node + 2];
      }
    }
  }
}

}  // namespace multizoom::zoom
