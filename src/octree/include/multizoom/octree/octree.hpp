#pragma once
/// The octree shared by tree gravity and the SPH neighbour search. Built from Morton-sorted copies
/// of the positions
// (the caller's arrays are never reordered), with per-node mass, centre of mass, geometric cell,
// offset of the centre of mass from the cell centre, and traceless quadrupole about the centre of
// mass. The build is deterministic: the same input gives the same nodes in the same order.
#include <array>
#include <cstdint>
#include <vector>

namespace multizoom {

/// An octree over a point set (structure of arrays; see the comments on each member).
struct Octree {
  // Root cube.
  std::array<double, 3> lo{};
  double size = 0;
  // Sources in Morton order: positions, masses and their index in the caller's arrays.
  std::vector<double> x, y, z, m;
  std::vector<std::uint32_t> index;
  std::vector<std::uint64_t> key;
  // Nodes (structure of arrays). Children of a node are contiguous, after their parent.
  std::vector<double> cx, cy, cz, mass;  // centre of mass, total mass
  std::vector<double> gx, gy, gz, half;  // geometric cell centre, half side
  std::vector<double> delta;             // |centre of mass - cell centre|
  // traceless Q = sum m (3 s s - s^2 I): xx xy xz yy yz zz
  std::vector<std::array<double, 6>> quad;
  std::vector<double> trace2;  // sum m s^2 about the centre of mass
  // quad / (mass[0] size^2) in single precision, for the interaction lists: the root's mass and
  // side as units keep it finite whatever the unit system
  std::vector<std::array<float, 6>> quadf;
  std::vector<std::int32_t> first_child;  // -1 for a leaf
  std::vector<std::uint8_t> n_child;
  std::vector<std::uint32_t> begin, end;  // particle range in Morton order

  /// Number of nodes.
  std::size_t n_nodes() const { return begin.size(); }
  /// True when node i has no children.
  bool leaf(std::size_t i) const { return first_child[i] < 0; }
};

// Builds the tree of the points in the cube [lo, lo + size)^3 (positions outside are clamped into
// the edge cells for the key; their true positions are used for the moments), leaves of at most
// `leaf_size` particles.
/// Builds the tree of the n points (x, y, z) with masses m (see above). Without `moments` only the
/// topology, the geometric cells and the members (x, y, z, m in tree order) are set: the node
/// masses, centres of mass and multipoles are left empty (neighbour searches need none of them).
/// Arrays of a tree built before are reused (no reallocation when the sizes do not grow).
void build_octree(Octree& t, const double* x, const double* y, const double* z, const double* m,
                  std::size_t n, std::array<double, 3> lo, double size, int leaf_size,
                  bool moments = true);

/// The smallest cube enclosing the points (slightly enlarged).
void bounding_cube(const double* x, const double* y, const double* z, std::size_t n,
                   std::array<double, 3>& lo, double& size);

}  // namespace multizoom
