#include "multizoom/ics/multilevel.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "multizoom/core/error.hpp"

namespace multizoom::ics {

namespace {

// One term of a 1-D interpolation: parent storage index and weight.
struct Tap {
  int index[4];
  double weight[4];
  int count;
};

// The taps of child storage point j of one axis whose parent coordinate is m + 1/2 + j / 2 (in
// parent storage spacings): the parent point itself when it is an integer (odd j), else the
// 4-point cubic (Lagrange) mid-point weights (-1, 9, 9, -1) / 16, exact for cubics.
Tap tap(int m, int j, int cells, bool periodic) {
  Tap t{};
  auto idx = [&](int i) { return periodic ? ((i % cells) + cells) % cells : i; };
  if (j % 2 == 1) {
    t.count = 1;
    t.index[0] = idx(m + (j + 1) / 2);
    t.weight[0] = 1.0;
    return t;
  }
  const int a = m + j / 2;
  static constexpr double w[4] = {-1.0 / 16, 9.0 / 16, 9.0 / 16, -1.0 / 16};
  t.count = 4;
  for (int q = 0; q < 4; ++q) {
    t.index[q] = idx(a - 1 + q);
    t.weight[q] = w[q];
    if (t.index[q] < 0 || t.index[q] >= cells)
      throw std::logic_error("multilevel: interpolation outside the parent grid");
  }
  return t;
}

// The integer m with child origin = parent origin + (m + 1/2) parent spacing, per axis.
std::array<int, 3> offsets(const DisplacementGrid& parent, const std::array<double, 3>& origin) {
  std::array<int, 3> m{};
  for (int a = 0; a < 3; ++a)
    m[a] = static_cast<int>(std::lround((origin[a] - parent.origin[a]) / parent.spacing - 0.5));
  return m;
}

}  // namespace

DisplacementGrid level1_grid(const GaussianField& f) {
  DisplacementGrid g;
  g.level = 1;
  g.n = f.n;
  g.cells = 2 * f.n;
  g.spacing = f.box / g.cells;
  g.box = f.box;
  g.periodic = true;
  // Points (j / 2 + 1/2 + shift) L / n with shift -1/2: j L / (2n).
  g.psi = displacement(f, -0.5, 2);
  return g;
}

std::array<double, 3> child_origin(const DisplacementGrid& parent, std::array<double, 3> center,
                                   const std::string& what) {
  const double h = parent.spacing;  // the child's particle spacing
  const double side = parent.n * h;
  std::array<double, 3> o{};
  for (int a = 0; a < 3; ++a) {
    const double pc = parent.origin[a] + 0.5 * parent.side();
    center[a] += parent.box * std::round((pc - center[a]) / parent.box);
    const double m = std::round((center[a] - 0.5 * side - parent.origin[a]) / h - 0.5);
    if (!parent.periodic && (m < 1 || m > parent.n - 2)) {
      const double lo = parent.origin[a] + 0.5 * side + 1.5 * h;
      const double hi = parent.origin[a] + parent.side() - 0.5 * side - 1.5 * h;
      throw InputError(fmt::format(
          "{}: the level-{} sub-box (side {:g}) must lie inside the level-{} region [{:g}, {:g}) "
          "with a margin of 1.5 spacings along {}: the centre's {} must be within [{:g}, {:g}], "
          "got {:g}",
          what, parent.level + 1, side, parent.level, parent.origin[a],
          parent.origin[a] + parent.side(), "xyz"[a], "xyz"[a], lo, hi, center[a]));
    }
    o[a] = parent.origin[a] + (m + 0.5) * h;
  }
  return o;
}

std::uint64_t level_seed(std::uint64_t seed, int level) {
  if (level <= 1) return seed;
  // splitmix64 of the seed and the level.
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(level);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

DisplacementGrid child_grid(const DisplacementGrid& parent, const std::array<double, 3>& origin,
                            const GaussianField& small) {
  const int n = parent.n, c = 2 * n, pc = parent.cells;
  if (small.n != n) throw std::invalid_argument("child_grid: the small-scale field's n differs");
  DisplacementGrid g;
  g.level = parent.level + 1;
  g.n = n;
  g.cells = c;
  g.spacing = 0.5 * parent.spacing;
  g.origin = origin;
  g.box = parent.box;
  g.periodic = false;
  const std::array<int, 3> m = offsets(parent, origin);
  std::array<std::vector<Tap>, 3> taps;
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < c; ++j) taps[a].push_back(tap(m[a], j, pc, parent.periodic));
  // The new modes on the child's storage points j d / 2 from its origin (d the field's cell).
  g.psi = displacement(small, -0.5, 2);
  const std::size_t pcs = static_cast<std::size_t>(pc);
  for (int axis = 0; axis < 3; ++axis) {
    const Grid& src = parent.psi[axis];
    Grid& dst = g.psi[axis];
#pragma omp parallel for schedule(static)
    for (int i = 0; i < c; ++i)
      for (int j = 0; j < c; ++j)
        for (int l = 0; l < c; ++l) {
          const Tap &ti = taps[0][i], &tj = taps[1][j], &tl = taps[2][l];
          double sum = 0;
          for (int p = 0; p < ti.count; ++p)
            for (int q = 0; q < tj.count; ++q) {
              const std::size_t row = (ti.index[p] * pcs + tj.index[q]) * pcs;
              const double w = ti.weight[p] * tj.weight[q];
              for (int r = 0; r < tl.count; ++r) sum += w * tl.weight[r] * src[row + tl.index[r]];
            }
          dst[(static_cast<std::size_t>(i) * c + j) * c + l] += sum;
        }
  }
  return g;
}

std::array<Grid, 3> level_particles(const DisplacementGrid& g, int parity) {
  const std::size_t n = static_cast<std::size_t>(g.n), c = static_cast<std::size_t>(g.cells);
  std::array<Grid, 3> out;
  for (int axis = 0; axis < 3; ++axis) {
    out[axis].resize(n * n * n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t l = 0; l < n; ++l)
          out[axis][(i * n + j) * n + l] =
              g.psi[axis][((2 * i + parity) * c + 2 * j + parity) * c + 2 * l + parity];
  }
  return out;
}

std::array<double, 3> interpolate_periodic(const DisplacementGrid& g,
                                           const std::array<double, 3>& x) {
  if (!g.periodic) throw std::invalid_argument("interpolate_periodic: the grid does not wrap");
  const int c = g.cells;
  int base[3];
  double w[3][4];
  for (int a = 0; a < 3; ++a) {
    const double u = (x[a] - g.origin[a]) / g.spacing;
    const double fl = std::floor(u), t = u - fl;
    base[a] = static_cast<int>(fl) - 1;
    w[a][0] = -t * (t - 1) * (t - 2) / 6;
    w[a][1] = (t + 1) * (t - 1) * (t - 2) / 2;
    w[a][2] = -(t + 1) * t * (t - 2) / 2;
    w[a][3] = (t + 1) * t * (t - 1) / 6;
  }
  auto wrap = [c](int i) { return static_cast<std::size_t>(((i % c) + c) % c); };
  std::array<double, 3> out{0, 0, 0};
  const std::size_t cs = static_cast<std::size_t>(c);
  for (int p = 0; p < 4; ++p)
    for (int q = 0; q < 4; ++q) {
      const std::size_t row = (wrap(base[0] + p) * cs + wrap(base[1] + q)) * cs;
      const double wpq = w[0][p] * w[1][q];
      for (int r = 0; r < 4; ++r) {
        const std::size_t idx = row + wrap(base[2] + r);
        const double ww = wpq * w[2][r];
        for (int a = 0; a < 3; ++a) out[a] += ww * g.psi[a][idx];
      }
    }
  return out;
}

}  // namespace multizoom::ics
