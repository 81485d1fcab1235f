#pragma once
// Private: the neighbour search of the density and force loops by groups of targets. Targets are
// grouped by tree node (at most kGroupSize members each); one walk per group collects every tree
// member that can lie within reach of any target of the group, as positions relative to the
// group's centre with the periodic image fixed per leaf. The per-target loops then run over that
// contiguous candidate list (vectorisable, no tree walking per target), and the density iteration
// reuses it for every Newton step.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "multizoom/core/parallel.hpp"
#include "multizoom/octree/neighbours.hpp"

namespace multizoom::sph {

inline constexpr std::uint32_t kGroupSize = 32;
// Groups handed to a thread at a time (dynamic schedule): consecutive groups are neighbours in
// space and write neighbouring results, so handing them out one by one to alternating threads
// makes the threads share cache lines (8: -7 % per step on 2 threads at 1e5 particles).
inline constexpr int kGroupChunk = 8;

// A group of targets: a contiguous range of the tree order.
struct TargetRange {
  std::uint32_t begin, end;
};

// The groups below node i (see target_groups), appended to `out` in tree order.
inline void target_groups_below(const Octree& t, std::uint32_t i, std::uint32_t max_size,
                                std::vector<TargetRange>& out) {
  if (t.leaf(i) || t.end[i] - t.begin[i] <= max_size) {
    out.push_back({t.begin[i], t.end[i]});
    return;
  }
  // Children cover consecutive ranges: runs of small ones are merged, large ones split further.
  const std::uint32_t f = static_cast<std::uint32_t>(t.first_child[i]);
  TargetRange run{t.begin[f], t.begin[f]};
  for (std::uint32_t c = f; c < f + t.n_child[i]; ++c) {
    const std::uint32_t count = t.end[c] - t.begin[c];
    if (count > max_size && !t.leaf(c)) {
      if (run.end > run.begin) out.push_back(run);
      target_groups_below(t, c, max_size, out);
      run = {t.end[c], t.end[c]};
      continue;
    }
    if (run.end > run.begin && run.end - run.begin + count > max_size) {
      out.push_back(run);
      run = {t.begin[c], t.begin[c]};
    }
    run.end = t.end[c];
  }
  if (run.end > run.begin) out.push_back(run);
}

// A partition of the members into groups of at most `max_size` (a leaf larger than that is one
// group): nodes holding at most `max_size` members whose parent holds more, with consecutive
// sibling nodes merged while together they hold at most `max_size`. A node just above the limit
// then gives two or three groups rather than up to eight small ones (a jittered lattice of 100^3
// has cells of about 30 members whose children hold about 4: without merging the groups held 12
// targets on average, and each group costs one walk).
inline std::vector<TargetRange> target_groups(const Octree& t, std::uint32_t max_size) {
  std::vector<TargetRange> out;
  if (t.n_nodes() > 0) target_groups_below(t, 0, max_size, out);
  return out;
}

// The bounding box of a group's members.
struct GroupBox {
  double c[3];     // centre
  double half[3];  // half extent per axis
};

/// The bounding box of the members r.
inline GroupBox group_box(const Octree& t, TargetRange r) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::uint32_t j = r.begin; j < r.end; ++j) {
    const double p[3] = {t.x[j], t.y[j], t.z[j]};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  GroupBox g{};
  for (int a = 0; a < 3; ++a) {
    g.c[a] = 0.5 * (lo[a] + hi[a]);
    g.half[a] = 0.5 * (hi[a] - lo[a]);
  }
  return g;
}

// A tree node packed for the group walks (one cache line instead of eight separate arrays).
struct WalkCell {
  double gx, gy, gz, half;   // geometric cell
  double hmax;               // largest smoothing length below (force loop; 0 until set)
  std::uint32_t begin, end;  // member range in tree order
  std::int32_t first_child;  // -1 for a leaf
  std::uint32_t n_child;
};

inline std::vector<WalkCell> walk_cells(const Octree& t) {
  std::vector<WalkCell> c(t.n_nodes());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(c.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    c[i] = {t.gx[i],    t.gy[i],  t.gz[i],          t.half[i],   0.0,
            t.begin[i], t.end[i], t.first_child[i], t.n_child[i]};
  return c;
}

// Candidates of one group: tree-order indices, positions relative to the group centre (double,
// and single-precision copies for the selection of each target's neighbours) and masses. The
// arrays only grow (no reallocation once warm); size() of them is not the count, n is.
struct Candidates {
  std::vector<std::uint32_t> idx;
  std::vector<double> x, y, z, m;
  std::vector<float> fx, fy, fz;
  std::size_t n = 0;
  void clear() { n = 0; }
  void reserve_more(std::size_t extra) {
    if (n + extra <= idx.size()) return;
    const std::size_t cap = std::max(2 * idx.size(), n + extra);
    idx.resize(cap);
    for (auto* v : {&x, &y, &z, &m}) v->resize(cap);
    for (auto* v : {&fx, &fy, &fz}) v->resize(cap);
  }
};

// Collects the members closer than radius(leaf) to the group box, walking the leaves whose cell
// (nearest image of the group) comes closer than radius(node) to it; radius(node) must bound
// radius(descendant). Returns false, with `out` incomplete, when a leaf is too large for one image
// to serve all of its members (tiny periodic boxes: radius + leaf and group half sizes >= half a
// side); the caller then falls back to per-target queries.
template <class Radius>
bool gather(const Octree& t, const std::vector<WalkCell>& cells, const Periodicity& per,
            const GroupBox& g, Radius&& radius, std::vector<std::uint32_t>& stack,
            Candidates& out) {
  out.clear();
  stack.clear();
  stack.push_back(0);
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    const WalkCell& n = cells[i];
    const double r = radius(n);
    const double d[3] = {per.wrap(n.gx - g.c[0], 0), per.wrap(n.gy - g.c[1], 1),
                         per.wrap(n.gz - g.c[2], 2)};
    double e2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double e = std::max(0.0, std::abs(d[a]) - n.half - g.half[a]);
      e2 += e * e;
    }
    if (e2 >= r * r) continue;
    if (n.first_child >= 0) {
      const std::uint32_t f = static_cast<std::uint32_t>(n.first_child);
      for (std::uint32_t c = f + n.n_child; c-- > f;) stack.push_back(c);
      continue;
    }
    // One image for the whole leaf: the cell centre's nearest image relative to the group.
    double shift[3];
    const double cc[3] = {n.gx, n.gy, n.gz};
    for (int a = 0; a < 3; ++a) {
      shift[a] = d[a] - (cc[a] - g.c[a]);
      if (per.box[a] > 0 && r + n.half + g.half[a] >= 0.5 * per.box[a]) return false;
    }
    // Members themselves closer than r to the group box (a leaf's cell overhangs its members),
    // selected without branches: each is written, and kept by advancing the count.
    out.reserve_more(n.end - n.begin + 8);  // + 8: whole-vector stores past the count
    const double r2 = r * r;
    std::size_t k = out.n;
    std::uint32_t j = n.begin;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    // Eight members at a time, the kept ones compressed to the front of each store (intrinsics
    // with explicit zero sources: GCC 12 warns on those built on undefined vectors).
    {
      const __m512d ox = _mm512_set1_pd(shift[0]), oy = _mm512_set1_pd(shift[1]),
                    oz = _mm512_set1_pd(shift[2]);
      const __m512d cx = _mm512_set1_pd(g.c[0]), cy = _mm512_set1_pd(g.c[1]),
                    cz = _mm512_set1_pd(g.c[2]);
      const __m512d hx = _mm512_set1_pd(g.half[0]), hy = _mm512_set1_pd(g.half[1]),
                    hz = _mm512_set1_pd(g.half[2]);
      const __m512d zero = _mm512_setzero_pd(), vr2 = _mm512_set1_pd(r2);
      const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
      for (; j < n.end; j += 8) {
        const std::uint32_t left = n.end - j;
        const __mmask8 live =
            left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
        const __m512d qx =
            _mm512_sub_pd(_mm512_add_pd(_mm512_maskz_loadu_pd(live, &t.x[j]), ox), cx);
        const __m512d qy =
            _mm512_sub_pd(_mm512_add_pd(_mm512_maskz_loadu_pd(live, &t.y[j]), oy), cy);
        const __m512d qz =
            _mm512_sub_pd(_mm512_add_pd(_mm512_maskz_loadu_pd(live, &t.z[j]), oz), cz);
        const __m512d ex =
            _mm512_mask_max_pd(zero, 0xff, zero, _mm512_sub_pd(_mm512_abs_pd(qx), hx));
        const __m512d ey =
            _mm512_mask_max_pd(zero, 0xff, zero, _mm512_sub_pd(_mm512_abs_pd(qy), hy));
        const __m512d ez =
            _mm512_mask_max_pd(zero, 0xff, zero, _mm512_sub_pd(_mm512_abs_pd(qz), hz));
        const __m512d ee = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey)), _mm512_mul_pd(ez, ez));
        const __mmask8 m = _mm512_mask_cmp_pd_mask(live, ee, vr2, _CMP_LT_OQ);
        const __m512d mass = _mm512_maskz_loadu_pd(live, &t.m[j]);
        _mm512_storeu_pd(&out.x[k], _mm512_maskz_compress_pd(m, qx));
        _mm512_storeu_pd(&out.y[k], _mm512_maskz_compress_pd(m, qy));
        _mm512_storeu_pd(&out.z[k], _mm512_maskz_compress_pd(m, qz));
        _mm512_storeu_pd(&out.m[k], _mm512_maskz_compress_pd(m, mass));
        _mm256_storeu_ps(&out.fx[k], _mm256_maskz_compress_ps(m, _mm512_maskz_cvtpd_ps(0xff, qx)));
        _mm256_storeu_ps(&out.fy[k], _mm256_maskz_compress_ps(m, _mm512_maskz_cvtpd_ps(0xff, qy)));
        _mm256_storeu_ps(&out.fz[k], _mm256_maskz_compress_ps(m, _mm512_maskz_cvtpd_ps(0xff, qz)));
        const __m256i ids = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), iota);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(&out.idx[k]),
                            _mm256_maskz_compress_epi32(m, ids));
        k += static_cast<std::size_t>(__builtin_popcount(m));
      }
    }
#endif
    for (; j < n.end; ++j) {
      const double qx = t.x[j] + shift[0] - g.c[0], qy = t.y[j] + shift[1] - g.c[1],
                   qz = t.z[j] + shift[2] - g.c[2];
      const double ex = std::max(0.0, std::abs(qx) - g.half[0]),
                   ey = std::max(0.0, std::abs(qy) - g.half[1]),
                   ez = std::max(0.0, std::abs(qz) - g.half[2]);
      out.idx[k] = j;
      out.x[k] = qx;
      out.y[k] = qy;
      out.z[k] = qz;
      out.m[k] = t.m[j];
      out.fx[k] = static_cast<float>(qx);
      out.fy[k] = static_cast<float>(qy);
      out.fz[k] = static_cast<float>(qz);
      k += ex * ex + ey * ey + ez * ez < r2 ? 1 : 0;
    }
    out.n = k;
  }
  return true;
}

}  // namespace multizoom::sph
