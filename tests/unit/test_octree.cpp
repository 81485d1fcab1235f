// The octree (src/octree): structure invariants and the range query against brute force, isolated
// and in periodic boxes that are not cubes (the SPH neighbour search needs both).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "multizoom/octree/neighbours.hpp"
#include "multizoom/octree/octree.hpp"

namespace mz = multizoom;

namespace {

struct Points {
  std::vector<double> x, y, z, m;
};

// Uniform points in [0, Lx) x [0, Ly) x [0, Lz) plus a dense clump (clustered trees are deeper).
Points make_points(std::size_t n, std::array<double, 3> L, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.01);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const bool clump = i % 3 == 0;
    double c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = clump ? 0.5 * L[a] + g(rng) * L[a] : u(rng) * L[a];
      c[a] -= L[a] * std::floor(c[a] / L[a]);
    }
    p.x.push_back(c[0]);
    p.y.push_back(c[1]);
    p.z.push_back(c[2]);
    p.m.push_back(1.0 + u(rng));
  }
  return p;
}

}  // namespace

TEST(Octree, NodesPartitionThePointsAndMomentsAdd) {
  const Points p = make_points(5000, {1, 1, 1}, 1);
  mz::Octree t;
  mz::build_octree(t, p.x.data(), p.y.data(), p.z.data(), p.m.data(), p.x.size(), {0, 0, 0}, 1.0,
                   8);
  // Root covers all; children partition their parent's range; leaves hold <= 8 (or one key).
  EXPECT_EQ(t.begin[0], 0u);
  EXPECT_EQ(t.end[0], p.x.size());
  double total = 0;
  for (double m : p.m) total += m;
  EXPECT_NEAR(t.mass[0], total, 1e-12 * total);  // mass adds up exactly up to rounding
  for (std::size_t i = 0; i < t.n_nodes(); ++i) {
    if (t.leaf(i)) continue;
    const std::size_t f = static_cast<std::size_t>(t.first_child[i]);
    EXPECT_EQ(t.begin[f], t.begin[i]);
    EXPECT_EQ(t.end[f + t.n_child[i] - 1], t.end[i]);
    for (std::size_t c = f; c + 1 < f + t.n_child[i]; ++c) EXPECT_EQ(t.end[c], t.begin[c + 1]);
    for (std::size_t c = f; c < f + t.n_child[i]; ++c) EXPECT_GT(c, i);  // children after parents
  }
  // Every point lies inside its leaf's cell.
  for (std::size_t i = 0; i < t.n_nodes(); ++i) {
    if (!t.leaf(i)) continue;
    for (std::uint32_t j = t.begin[i]; j < t.end[i]; ++j) {
      EXPECT_LE(std::abs(t.x[j] - t.gx[i]), t.half[i] * (1 + 1e-12));
      EXPECT_LE(std::abs(t.y[j] - t.gy[i]), t.half[i] * (1 + 1e-12));
      EXPECT_LE(std::abs(t.z[j] - t.gz[i]), t.half[i] * (1 + 1e-12));
    }
  }
}

// The query must return exactly the brute-force set: any missed or extra point fails.
void check_queries(const Points& p, const mz::Periodicity& per, std::array<double, 3> lo,
                   double size, double max_radius, unsigned seed) {
  mz::Octree t;
  mz::build_octree(t, p.x.data(), p.y.data(), p.z.data(), p.m.data(), p.x.size(), lo, size, 8);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::uint32_t> stack;
  std::size_t nonempty = 0;
  for (int q = 0; q < 300; ++q) {
    // Query points: random, on particles, and near the faces where images matter.
    double x = lo[0] + u(rng) * size, y = lo[1] + u(rng) * size, z = lo[2] + u(rng) * size;
    if (per.box[0] > 0) {
      x = (q % 4 == 0 ? 0.999 + 0.001 * u(rng) : u(rng)) * per.box[0];
      y = u(rng) * per.box[1];
      z = (q % 5 == 0 ? 0.001 * u(rng) : u(rng)) * per.box[2];
    }
    if (q % 7 == 0) {
      const std::size_t k = static_cast<std::size_t>(u(rng) * p.x.size());
      x = p.x[k];
      y = p.y[k];
      z = p.z[k];
    }
    const double radius = max_radius * (0.05 + 0.95 * u(rng));
    std::vector<std::uint32_t> got;
    const std::size_t n =
        mz::for_each_within(t, per, x, y, z, radius, stack,
                            [&](std::uint32_t j, double) { got.push_back(t.index[j]); });
    EXPECT_EQ(n, got.size());
    std::sort(got.begin(), got.end());
    const auto want =
        mz::brute_within(p.x.data(), p.y.data(), p.z.data(), p.x.size(), per, x, y, z, radius);
    ASSERT_EQ(got, want) << "query " << q << " at (" << x << ", " << y << ", " << z << ") r "
                         << radius;
    nonempty += want.empty() ? 0 : 1;
  }
  EXPECT_GT(nonempty, 200u);  // the comparison is not vacuous
}

TEST(OctreeQuery, IsolatedMatchesBruteForce) {
  const Points p = make_points(4000, {1, 1, 1}, 2);
  std::array<double, 3> lo{};
  double size = 0;
  mz::bounding_cube(p.x.data(), p.y.data(), p.z.data(), p.x.size(), lo, size);
  check_queries(p, mz::Periodicity{}, lo, size, 0.15, 3);
}

TEST(OctreeQuery, PeriodicCubeMatchesBruteForce) {
  const Points p = make_points(4000, {1, 1, 1}, 4);
  check_queries(p, mz::Periodicity{{1, 1, 1}}, {0, 0, 0}, 1.0, 0.2, 5);
}

TEST(OctreeQuery, PeriodicNonCubicBoxMatchesBruteForce) {
  // A Sod-tube-like box 1 x 1/8 x 1/8: the root cube has side 1, the short axes wrap at 1/8.
  const std::array<double, 3> L{1.0, 0.125, 0.125};
  const Points p = make_points(4000, L, 6);
  check_queries(p, mz::Periodicity{L}, {0, 0, 0}, 1.0, 0.06, 7);
}
