#pragma once
/// The cubic zoom region, and the tidal grid sampled over it: nodes at lo + (i, j, k) size / (n -
/// 1) so that the grid covers the region including its faces, read back by trilinear
/// (cloud-in-cell) interpolation.
#include <array>
#include <cstddef>
#include <cstdint>

namespace multizoom::zoom {

/// A cube [lo, lo + size)^3 in the top-level frame.
struct Region {
  std::array<double, 3> lo{};  ///< corner
  double size = 0;             ///< side
  /// True when (x, y, z) lies inside (half-open faces).
  bool contains(double x, double y, double z) const {
    return x >= lo[0] && x < lo[0] + size && y >= lo[1] && y < lo[1] + size && z >= lo[2] &&
           z < lo[2] + size;
  }
  /// Distance from (x, y, z) to the cube (0 inside).
  double distance(double x, double y, double z) const;
  /// The region of a centre and a side.
  static Region centred(std::array<double, 3> c, double s) {
    return Region{{c[0] - 0.5 * s, c[1] - 0.5 * s, c[2] - 0.5 * s}, s};
  }
};

/// Position of node (i, j, k) of an n^3 grid over `r`.
std::array<double, 3> node_position(const Region& r, int n, int i, int j, int k);

/// Trilinear interpolation at (x, y, z) of a vector field given at the n^3 nodes over `r`
/// (3 floats per node, node (i, j, k) at 3 ((i n + j) n + k)); points outside use the nearest
/// face's values. Adds w times the result to out.
void interpolate_add(const float* field, int n, const Region& r, double x, double y, double z,
                     double w, double out[3]);

/// The same with cubic Lagrange interpolation through the 4 nearest nodes per axis (quadratic
/// through 3 at the faces): errors fall as h^4 instead of h^2 for smooth fields.
void interpolate_cubic_add(const float* field, int n, const Region& r, double x, double y, double z,
                           double w, double out[3]);

}  // namespace multizoom::zoom
