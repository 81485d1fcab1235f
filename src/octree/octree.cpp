#include "multizoom/octree/octree.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "multizoom/core/morton.hpp"
#include "multizoom/core/parallel.hpp"

namespace multizoom {

namespace {

constexpr int kBits = 21;

// One subtree build writes into a local node buffer; buffers are concatenated in order.
struct NodeBuf {
  std::vector<std::uint32_t> begin, end;
  std::vector<std::int32_t> first_child;
  std::vector<std::uint8_t> n_child;
  std::vector<std::uint8_t> level;
  std::vector<std::uint64_t> prefix;  // key of the cell's corner
  std::size_t size() const { return begin.size(); }
  std::size_t add(std::uint32_t b, std::uint32_t e, int lev, std::uint64_t pre) {
    begin.push_back(b);
    end.push_back(e);
    first_child.push_back(-1);
    n_child.push_back(0);
    level.push_back(static_cast<std::uint8_t>(lev));
    prefix.push_back(pre);
    return begin.size() - 1;
  }
};

// Splits node `i` of buffer `nb` into its non-empty children (3 key bits at its level).
void split(NodeBuf& nb, std::size_t i, const std::vector<std::uint64_t>& key) {
  const int lev = nb.level[i];
  const int shift = 3 * (kBits - 1 - lev);
  std::uint32_t b = nb.begin[i];
  const std::uint32_t e = nb.end[i];
  const std::size_t first = nb.size();
  for (std::uint64_t oct = 0; oct < 8 && b < e; ++oct) {
    // Particles of this octant: keys with the 3 bits at `shift` equal to oct.
    const std::uint64_t pre = nb.prefix[i] | (oct << shift);
    const std::uint64_t limit = pre + (std::uint64_t{1} << shift);
    const auto it = std::lower_bound(key.begin() + b, key.begin() + e, limit);
    const auto stop = static_cast<std::uint32_t>(it - key.begin());
    if (stop > b) nb.add(b, stop, lev + 1, pre);
    b = stop;
  }
  nb.first_child[i] = static_cast<std::int32_t>(first);
  nb.n_child[i] = static_cast<std::uint8_t>(nb.size() - first);
}

// Depth-first build of the subtree rooted at node `root` of `nb`.
void build_subtree(NodeBuf& nb, std::size_t root, const std::vector<std::uint64_t>& key,
                   int leaf_size) {
  std::vector<std::size_t> stack{root};
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    if (nb.end[i] - nb.begin[i] <= static_cast<std::uint32_t>(leaf_size) || nb.level[i] >= kBits)
      continue;
    split(nb, i, key);
    const std::size_t f = static_cast<std::size_t>(nb.first_child[i]);
    for (std::size_t c = f + nb.n_child[i]; c-- > f;) stack.push_back(c);
  }
}

// Stable LSD radix sort of the 63-bit keys with their indices: 8 passes of 8 bits. Keys already
// in order (a run keeps its particles Morton-ordered) cost one check. Each pass counts the digits
// of contiguous chunks in parallel and scatters every chunk from its own offsets; a stable sort has
// one result, so the order does not depend on the thread count.
void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& idx) {
  const std::size_t n = keys.size();
  if (std::is_sorted(keys.begin(), keys.end())) return;
  // Ping-pong between the arrays and uninitialised buffers (no zeroing of 12 bytes per key).
  std::unique_ptr<std::uint64_t[]> kbuf(new std::uint64_t[n]);
  std::unique_ptr<std::uint32_t[]> ibuf(new std::uint32_t[n]);
  std::uint64_t *ks = keys.data(), *kd = kbuf.get();
  std::uint32_t *is = idx.data(), *id = ibuf.get();
  const bool par = static_cast<std::ptrdiff_t>(n) > 4 * kParallelThreshold;
  const int nt = par ? std::max(1, omp_get_max_threads()) : 1;
  std::vector<std::array<std::size_t, 256>> offset(static_cast<std::size_t>(nt));
  for (int pass = 0; pass < 8; ++pass) {
    const int sh = 8 * pass;
    bool skip = false;
#pragma omp parallel num_threads(nt) if (par)
    {
      const int tid = omp_get_thread_num();
      const int nth = omp_get_num_threads();
      const std::size_t b = n * static_cast<std::size_t>(tid) / static_cast<std::size_t>(nth);
      const std::size_t e = n * static_cast<std::size_t>(tid + 1) / static_cast<std::size_t>(nth);
      // Counts and offsets in a thread-local array: the shared table is touched once per pass
      // (incrementing it in place had both threads write the cache lines where their rows meet,
      // and made the sort 3.5x slower on two threads than on one).
      std::array<std::size_t, 256> cnt{};
      for (std::size_t i = b; i < e; ++i) ++cnt[(ks[i] >> sh) & 0xff];
      offset[static_cast<std::size_t>(tid)] = cnt;
#pragma omp barrier
#pragma omp single
      {
        // Exclusive prefix over (digit, chunk); a digit shared by every key skips the pass.
        std::size_t run = 0;
        for (int d = 0; d < 256; ++d) {
          std::size_t total = 0;
          for (int c = 0; c < nth; ++c) {
            const std::size_t v = offset[static_cast<std::size_t>(c)][d];
            offset[static_cast<std::size_t>(c)][d] = run;
            run += v;
            total += v;
          }
          if (total == n) skip = true;
        }
      }
      cnt = offset[static_cast<std::size_t>(tid)];
      if (!skip)
        for (std::size_t i = b; i < e; ++i) {
          const std::size_t pos = cnt[(ks[i] >> sh) & 0xff]++;
          kd[pos] = ks[i];
          id[pos] = is[i];
        }
    }
    if (skip) continue;
    std::swap(ks, kd);
    std::swap(is, id);
  }
  if (ks != keys.data()) {
    const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) num_threads(nt) if (par)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      keys[i] = ks[i];
      idx[i] = is[i];
    }
  }
}

}  // namespace

void bounding_cube(const double* x, const double* y, const double* z, std::size_t n,
                   std::array<double, 3>& lo, double& size) {
  double mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < n; ++i) {
    mn[0] = std::min(mn[0], x[i]);
    mx[0] = std::max(mx[0], x[i]);
    mn[1] = std::min(mn[1], y[i]);
    mx[1] = std::max(mx[1], y[i]);
    mn[2] = std::min(mn[2], z[i]);
    mx[2] = std::max(mx[2], z[i]);
  }
  if (n == 0) {
    lo = {0, 0, 0};
    size = 1;
    return;
  }
  size = std::max({mx[0] - mn[0], mx[1] - mn[1], mx[2] - mn[2]});
  size = size > 0 ? size * (1.0 + 1e-6) : 1.0;
  const double pad = 0.5e-6 * size;
  lo = {mn[0] - pad, mn[1] - pad, mn[2] - pad};
}

void build_octree(Octree& t, const double* px, const double* py, const double* pz, const double* pm,
                  std::size_t n, std::array<double, 3> lo, double size, int leaf_size,
                  bool with_moments) {
  t.lo = lo;
  t.size = size;
  // Keys and Morton order.
  t.key.resize(n);
  t.index.resize(n);
  constexpr double kCells = 2097152.0;
  const double scale = kCells / size;
  auto cell = [&](double v, double l) {
    const double c = std::floor((v - l) * scale);
    return static_cast<std::uint32_t>(std::clamp(c, 0.0, kCells - 1.0));
  };
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    t.key[i] = morton_encode(cell(px[i], lo[0]), cell(py[i], lo[1]), cell(pz[i], lo[2]));
    t.index[i] = static_cast<std::uint32_t>(i);
  }
  radix_sort(t.key, t.index);
  t.x.resize(n);
  t.y.resize(n);
  t.z.resize(n);
  t.m.resize(n);
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const std::uint32_t j = t.index[i];
    t.x[i] = px[j];
    t.y[i] = py[j];
    t.z[i] = pz[j];
    t.m[i] = pm[j];
  }

  // Topology: a serial top part down to ~256 subtrees, then subtrees in parallel, concatenated in
  // order (deterministic whatever the thread count).
  NodeBuf top;
  top.add(0, static_cast<std::uint32_t>(n), 0, 0);
  std::vector<std::size_t> frontier{0};
  while (frontier.size() < 256) {
    std::vector<std::size_t> next;
    bool any = false;
    for (std::size_t i : frontier) {
      if (top.end[i] - top.begin[i] > static_cast<std::uint32_t>(leaf_size) &&
          top.level[i] < kBits) {
        split(top, i, t.key);
        any = true;
        for (std::size_t c = 0; c < top.n_child[i]; ++c)
          next.push_back(static_cast<std::size_t>(top.first_child[i]) + c);
      }
    }
    if (!any) break;
    frontier.swap(next);
  }
  // Frontier nodes (still unsplit leaves of `top` that may need splitting) become subtree roots.
  std::vector<std::size_t> roots;
  for (std::size_t i = 0; i < top.size(); ++i)
    if (top.first_child[i] < 0) roots.push_back(i);
  std::vector<NodeBuf> sub(roots.size());
  const std::ptrdiff_t nr = static_cast<std::ptrdiff_t>(roots.size());
#pragma omp parallel for schedule(dynamic, 1) if (sn > kParallelThreshold)
  for (std::ptrdiff_t r = 0; r < nr; ++r) {
    const std::size_t i = roots[r];
    NodeBuf& b = sub[r];
    b.add(top.begin[i], top.end[i], top.level[i], top.prefix[i]);
    build_subtree(b, 0, t.key, leaf_size);
  }
  // Concatenate: top nodes first, subtree nodes (excluding their root, which is the top node)
  // appended with children re-indexed.
  std::size_t total = top.size();
  std::vector<std::size_t> offset(roots.size());
  for (std::size_t r = 0; r < roots.size(); ++r) {
    offset[r] = total;
    total += sub[r].size() - 1;
  }
  t.begin.assign(top.begin.begin(), top.begin.end());
  t.end.assign(top.end.begin(), top.end.end());
  t.first_child.assign(top.first_child.begin(), top.first_child.end());
  t.n_child.assign(top.n_child.begin(), top.n_child.end());
  std::vector<std::uint8_t> level(top.level.begin(), top.level.end());
  std::vector<std::uint64_t> prefix(top.prefix.begin(), top.prefix.end());
  t.begin.resize(total);
  t.end.resize(total);
  t.first_child.resize(total);
  t.n_child.resize(total);
  level.resize(total);
  prefix.resize(total);
#pragma omp parallel for schedule(dynamic, 1) if (sn > kParallelThreshold)
  for (std::ptrdiff_t r = 0; r < nr; ++r) {
    const NodeBuf& b = sub[r];
    // Node k (> 0) of the subtree goes to offset + k - 1; node 0 is the top node roots[r].
    auto map = [&](std::size_t k) { return k == 0 ? roots[r] : offset[r] + k - 1; };
    for (std::size_t k = 0; k < b.size(); ++k) {
      const std::size_t d = map(k);
      t.begin[d] = b.begin[k];
      t.end[d] = b.end[k];
      t.n_child[d] = b.n_child[k];
      t.first_child[d] =
          b.first_child[k] < 0 ? -1 : static_cast<std::int32_t>(map(b.first_child[k]));
      level[d] = b.level[k];
      prefix[d] = b.prefix[k];
    }
  }

  // Geometry and moments, children before parents: process nodes in reverse order within the
  // subtrees (parallel), then the top part serially in reverse.
  // (Every node's entries are written below: resize, no zeroing, and no reallocation for a tree
  // rebuilt at the same size.)
  const std::size_t total_m = with_moments ? total : 0;
  for (auto* v : {&t.cx, &t.cy, &t.cz, &t.mass, &t.delta, &t.trace2}) v->resize(total_m);
  t.quad.resize(total_m);
  t.quadf.resize(total_m);
  for (auto* v : {&t.gx, &t.gy, &t.gz, &t.half}) v->resize(total);
  auto moments = [&](std::size_t i) {
    const auto c = morton_decode(prefix[i]);
    const double cellsize = size / static_cast<double>(1u << level[i]);
    const double unit = size / kCells;
    t.half[i] = 0.5 * cellsize;
    t.gx[i] = lo[0] + c[0] * unit + 0.5 * cellsize;
    t.gy[i] = lo[1] + c[1] * unit + 0.5 * cellsize;
    t.gz[i] = lo[2] + c[2] * unit + 0.5 * cellsize;
    if (!with_moments) return;
    double M = 0, X = 0, Y = 0, Z = 0, T = 0;
    std::array<double, 6> Q{};
    if (t.first_child[i] < 0) {
      for (std::uint32_t j = t.begin[i]; j < t.end[i]; ++j) {
        M += t.m[j];
        X += t.m[j] * t.x[j];
        Y += t.m[j] * t.y[j];
        Z += t.m[j] * t.z[j];
      }
      X /= M;
      Y /= M;
      Z /= M;
      for (std::uint32_t j = t.begin[i]; j < t.end[i]; ++j) {
        const double dx = t.x[j] - X, dy = t.y[j] - Y, dz = t.z[j] - Z;
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double mj = t.m[j];
        T += mj * r2;
        Q[0] += mj * (3 * dx * dx - r2);
        Q[1] += mj * 3 * dx * dy;
        Q[2] += mj * 3 * dx * dz;
        Q[3] += mj * (3 * dy * dy - r2);
        Q[4] += mj * 3 * dy * dz;
        Q[5] += mj * (3 * dz * dz - r2);
      }
    } else {
      const std::size_t f = static_cast<std::size_t>(t.first_child[i]);
      for (std::size_t k = f; k < f + t.n_child[i]; ++k) {
        M += t.mass[k];
        X += t.mass[k] * t.cx[k];
        Y += t.mass[k] * t.cy[k];
        Z += t.mass[k] * t.cz[k];
      }
      X /= M;
      Y /= M;
      Z /= M;
      for (std::size_t k = f; k < f + t.n_child[i]; ++k) {
        const double dx = t.cx[k] - X, dy = t.cy[k] - Y, dz = t.cz[k] - Z;
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double mk = t.mass[k];
        const auto& q = t.quad[k];
        T += t.trace2[k] + mk * r2;
        Q[0] += q[0] + mk * (3 * dx * dx - r2);
        Q[1] += q[1] + mk * 3 * dx * dy;
        Q[2] += q[2] + mk * 3 * dx * dz;
        Q[3] += q[3] + mk * (3 * dy * dy - r2);
        Q[4] += q[4] + mk * 3 * dy * dz;
        Q[5] += q[5] + mk * (3 * dz * dz - r2);
      }
    }
    t.mass[i] = M;
    t.cx[i] = X;
    t.cy[i] = Y;
    t.cz[i] = Z;
    t.quad[i] = Q;
    t.trace2[i] = T;
    const double ddx = X - t.gx[i], ddy = Y - t.gy[i], ddz = Z - t.gz[i];
    t.delta[i] = std::sqrt(ddx * ddx + ddy * ddy + ddz * ddz);
  };
#pragma omp parallel for schedule(dynamic, 1) if (sn > kParallelThreshold)
  for (std::ptrdiff_t r = 0; r < nr; ++r) {
    const std::size_t count = sub[r].size() - 1;
    for (std::size_t k = count; k-- > 0;) moments(offset[r] + k);
    moments(roots[r]);
  }
  for (std::size_t i = top.size(); i-- > 0;)
    if (top.first_child[i] >= 0) moments(i);
  if (!with_moments || total == 0) return;
  // Single-precision quadrupoles in the root's units (mass[0] size^2): finite in any unit system.
  const double qscale = t.mass[0] > 0 && size > 0 ? 1.0 / (t.mass[0] * size * size) : 1.0;
  const std::ptrdiff_t nt = static_cast<std::ptrdiff_t>(total);
#pragma omp parallel for schedule(static) if (nt > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < nt; ++i)
    for (int k = 0; k < 6; ++k) t.quadf[i][k] = static_cast<float>(t.quad[i][k] * qscale);
}

}  // namespace multizoom
