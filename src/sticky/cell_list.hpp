#pragma once
// Private: a cell list over a set of points for fixed-radius pair searches (the sticky-particle
// candidates): cells at least `width` wide along every axis, the points sorted by cell (counting
// sort, stable), their coordinates copied in that order. Periodic axes tile the box side; open
// axes the points' extent. Queries visit every cell within a radius of a point's cell, each cell
// at most once even where the radius spans the whole periodic side.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "multizoom/octree/neighbours.hpp"

namespace multizoom::sticky {

class CellList {
 public:
  // Builds over the n points (x, y, z)[k] with cells of side >= width (fewer than about 2n
  // cells in all).
  // `disp` (optional) is each point's displacement, kept in cell order for the pair loop's
  // distance test.
  void build(const double* x, const double* y, const double* z, std::size_t n,
             const Periodicity& per, double width, const double* disp = nullptr) {
    per_ = per;
    const double* c[3] = {x, y, z};
    const double cap = std::max(1.0, std::ceil(std::cbrt(2.0 * static_cast<double>(n))));
    for (int a = 0; a < 3; ++a) {
      if (per.box[a] > 0) {
        lo_[a] = 0.0;
        extent_[a] = per.box[a];
      } else {
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t k = 0; k < n; ++k) {
          lo = std::min(lo, c[a][k]);
          hi = std::max(hi, c[a][k]);
        }
        lo_[a] = n ? lo : 0.0;
        extent_[a] = n ? std::max(hi - lo, 0.0) : 0.0;
      }
      const double cells = width > 0 ? std::floor(extent_[a] / width) : cap;
      nc_[a] = static_cast<int>(std::clamp(cells, 1.0, cap));
      // Periodic: the side tiled exactly (cells >= width unless a single cell spans the side);
      // open: never narrower than the width (an extent below it is one cell of that width).
      w_[a] = per.box[a] > 0 ? extent_[a] / nc_[a]
                             : std::max(extent_[a] / nc_[a], width > 0 ? width : 1.0);
    }
    const std::size_t ncells = static_cast<std::size_t>(nc_[0]) * nc_[1] * nc_[2];
    start_.assign(ncells + 1, 0);
    cell_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      cell_[k] = index(cell_of(x[k], 0), cell_of(y[k], 1), cell_of(z[k], 2));
      ++start_[cell_[k] + 1];
    }
    for (std::size_t c2 = 0; c2 < ncells; ++c2) start_[c2 + 1] += start_[c2];
    order_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order_[fill[cell_[k]]++] = static_cast<std::uint32_t>(k);
    sx_.resize(n);
    sy_.resize(n);
    sz_.resize(n);
    sd_.assign(n, 0.0);
    for (std::size_t s = 0; s < n; ++s) {
      sx_[s] = x[order_[s]];
      sy_[s] = y[order_[s]];
      sz_[s] = z[order_[s]];
      if (disp) sd_[s] = disp[order_[s]];
    }
  }

  // Calls visit(k, r2) for every point k (the build's numbering) within `radius` of (x, y, z),
  // minimum images on periodic axes.
  template <class Visit>
  void for_each_within(double x, double y, double z, double radius, Visit&& visit) const {
    const double p[3] = {x, y, z};
    int lo[3], hi[3];
    // The cells the cube [p - radius, p + radius] overlaps along each axis.
    for (int a = 0; a < 3; ++a) {
      // Cell coordinates in double, clamped before the casts (no overflow for any radius).
      const double f = (p[a] - lo_[a]) / w_[a], r = std::min(radius / w_[a], 4.0 * nc_[a] + 4.0);
      if (per_.box[a] > 0 && 2 * r + 1 >= nc_[a]) {
        lo[a] = 0;
        hi[a] = nc_[a] - 1;  // every cell of the axis once
      } else if (per_.box[a] > 0) {
        lo[a] = static_cast<int>(std::floor(f - r));
        hi[a] = static_cast<int>(std::floor(f + r));
      } else {
        lo[a] = std::max(0, static_cast<int>(std::floor(f - r)));
        hi[a] = std::min(nc_[a] - 1, static_cast<int>(std::floor(f + r)));
      }
    }
    const double r2max = radius * radius;
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k) {
          const std::size_t c = index(wrap(i, 0), wrap(j, 1), wrap(k, 2));
          for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) {
            const double dx = per_.wrap(sx_[s] - x, 0), dy = per_.wrap(sy_[s] - y, 1),
                         dz = per_.wrap(sz_[s] - z, 2);
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 < r2max) visit(order_[s], r2);
          }
        }
  }

  // True when the half-shell pair loop applies: at least 3 cells along every periodic axis (so
  // that the 13 forward neighbours of a cell are distinct cells, none of them itself).
  bool pairs_apply() const {
    for (int a = 0; a < 3; ++a)
      if (per_.box[a] > 0 && nc_[a] < 3) return false;
    return true;
  }

  // Calls visit(k, l, r2) once for every pair of points in the same or adjacent cells (k, l in
  // the build's numbering; r2 their squared distance, minimum image) whose displacements are both
  // at most dmax and whose distance is below radius + d_k + d_l, cell by cell over the cells
  // [c0, c1) (for OpenMP chunks): the cell itself (pairs within) and its 13 forward neighbours.
  // Requires pairs_apply().
  template <class Visit>
  void for_each_adjacent_pair(std::size_t c0, std::size_t c1, double radius, double dmax,
                              Visit&& visit) const {
    static constexpr int kForward[13][3] = {
        {0, 0, 1},  {0, 1, -1}, {0, 1, 0}, {0, 1, 1},  {1, -1, -1}, {1, -1, 0}, {1, -1, 1},
        {1, 0, -1}, {1, 0, 0},  {1, 0, 1}, {1, 1, -1}, {1, 1, 0},   {1, 1, 1}};
    auto pair = [&](std::uint32_t s, std::uint32_t t, double shx, double shy, double shz) {
      if (sd_[t] > dmax) return;
      const double dx = sx_[t] + shx - sx_[s], dy = sy_[t] + shy - sy_[s],
                   dz = sz_[t] + shz - sz_[s];
      const double r2 = dx * dx + dy * dy + dz * dz, reach = radius + sd_[s] + sd_[t];
      if (r2 < reach * reach) visit(order_[s], order_[t], r2);
    };
    for (std::size_t c = c0; c < c1; ++c) {
      const std::uint32_t b = start_[c], e = start_[c + 1];
      if (b == e) continue;
      // Within the cell and to the forward neighbours: plain differences, the periodic image
      // of a wrapped neighbour cell applied as a shift of its coordinates (cells are at least
      // three per periodic axis, so a neighbour is never its own image).
      for (std::uint32_t s = b; s < e; ++s) {
        if (sd_[s] > dmax) continue;
        for (std::uint32_t t = s + 1; t < e; ++t) pair(s, t, 0.0, 0.0, 0.0);
      }
      const int i = static_cast<int>(c / (static_cast<std::size_t>(nc_[1]) * nc_[2]));
      const int j = static_cast<int>((c / nc_[2]) % nc_[1]);
      const int k = static_cast<int>(c % nc_[2]);
      for (const auto& o : kForward) {
        int q[3] = {i + o[0], j + o[1], k + o[2]};
        double shift[3] = {0.0, 0.0, 0.0};
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (per_.box[a] > 0) {
            if (q[a] < 0) shift[a] = -per_.box[a];
            if (q[a] >= nc_[a]) shift[a] = per_.box[a];
            q[a] = wrap(q[a], a);
          } else {
            inside = inside && q[a] >= 0 && q[a] < nc_[a];
          }
        }
        if (!inside) continue;
        const std::size_t d = index(q[0], q[1], q[2]);
        const std::uint32_t db = start_[d], de = start_[d + 1];
        if (db == de) continue;
        for (std::uint32_t s = b; s < e; ++s) {
          if (sd_[s] > dmax) continue;
          for (std::uint32_t t = db; t < de; ++t) pair(s, t, shift[0], shift[1], shift[2]);
        }
      }
    }
  }

  // Number of cells.
  std::size_t cells() const { return start_.size() - 1; }

 private:
  int cell_of(double v, int a) const {
    const double c = std::floor((v - lo_[a]) / w_[a]);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(nc_[a] - 1)));
  }
  int wrap(int c, int a) const { return c < 0 ? c + nc_[a] : (c >= nc_[a] ? c - nc_[a] : c); }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * nc_[1] + j) * nc_[2] + k;
  }

  Periodicity per_;
  std::array<double, 3> lo_{}, extent_{}, w_{};
  std::array<int, 3> nc_{1, 1, 1};
  std::vector<std::uint32_t> start_, order_;
  std::vector<std::size_t> cell_;
  std::vector<double> sx_, sy_, sz_, sd_;
};

}  // namespace multizoom::sticky
