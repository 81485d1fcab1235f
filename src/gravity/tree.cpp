#include "multizoom/gravity/tree.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/octree/octree.hpp"

namespace multizoom::gravity {

TreeSolver::TreeSolver(const Params& p) : p_(p) {
  if (p_.box > 0) ewald_ = std::make_unique<EwaldTable>(p_.ewald_table);
}

TreeSolver::~TreeSolver() = default;

namespace {

// In a periodic box a group must be narrower than this (in box units) so that the Ewald
// correction is accurate as a Taylor expansion about its centre; wider groups (sparse regions) are
// split: nodes into their children, leaves by halving their Morton range (push_narrow).
constexpr double kTaylorRadius = 1.0 / 32.0;
// The smallest softening, relative to the root cell, that the single-precision kernels resolve.
constexpr double kMinSofteningOverRoot = 1e-10;

struct StackEntry {
  std::uint32_t node;
  bool fixed;         // image shift decided (always true when isolated)
  double sx, sy, sz;  // image shift subtracted from source positions
};

// A mass at a fixed point for the Ewald correction: the cut-level nodes and the particles of leaves
// larger than the cut.
struct CutEntry {
  double x, y, z, m;
  std::array<double, 6> M2;  // second moment sum m s s about (x, y, z): xx xy xz yy yz zz
};

// Geometry of one group of targets (tree order range of the target tree).
struct Group {
  double gx, gy, gz;  // bounding-box centre
  double radius;      // half diagonal of the bounding box
  std::uint32_t begin, end;
  double hx, hy, hz;  // bounding-box half extents
};

// Geometry of the targets [begin, end) of the target tree.
Group range_geometry(const Octree& tt, std::uint32_t begin, std::uint32_t end) {
  Group g;
  g.begin = begin;
  g.end = end;
  double mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::uint32_t k = g.begin; k < g.end; ++k) {
    mn[0] = std::min(mn[0], tt.x[k]);
    mx[0] = std::max(mx[0], tt.x[k]);
    mn[1] = std::min(mn[1], tt.y[k]);
    mx[1] = std::max(mx[1], tt.y[k]);
    mn[2] = std::min(mn[2], tt.z[k]);
    mx[2] = std::max(mx[2], tt.z[k]);
  }
  g.gx = 0.5 * (mn[0] + mx[0]);
  g.gy = 0.5 * (mn[1] + mx[1]);
  g.gz = 0.5 * (mn[2] + mx[2]);
  const double hx = 0.5 * (mx[0] - mn[0]), hy = 0.5 * (mx[1] - mn[1]), hz = 0.5 * (mx[2] - mn[2]);
  g.radius = std::sqrt(hx * hx + hy * hy + hz * hz);
  g.hx = hx;
  g.hy = hy;
  g.hz = hz;
  return g;
}

Group group_geometry(const Octree& tt, std::uint32_t node) {
  return range_geometry(tt, tt.begin[node], tt.end[node]);
}

// Splits the targets [begin, end) of one leaf (Morton-ordered keys) into groups no wider than
// `limit`: halves at the highest key bit where the first and last keys differ, recursively, so
// that a wide sparse leaf becomes a few narrow groups rather than single targets.
void push_narrow(const Octree& tt, std::uint32_t begin, std::uint32_t end, double limit,
                 std::vector<Group>& out) {
  const Group g = range_geometry(tt, begin, end);
  if (g.radius <= limit || end - begin == 1) {
    out.push_back(g);
    return;
  }
  const std::uint64_t diff = tt.key[begin] ^ tt.key[end - 1];
  if (diff == 0) {  // one key cell (coincident points): single targets
    for (std::uint32_t k = begin; k < end; ++k) out.push_back(range_geometry(tt, k, k + 1));
    return;
  }
  const int bit = 63 - __builtin_clzll(diff);
  const std::uint64_t split = (tt.key[end - 1] >> bit) << bit;  // first key with the bit set
  const auto it = std::lower_bound(tt.key.begin() + begin, tt.key.begin() + end, split);
  const auto mid = static_cast<std::uint32_t>(it - tt.key.begin());
  push_narrow(tt, begin, mid, limit, out);
  push_narrow(tt, mid, end, limit, out);
}

// Per-thread target coordinates and results of one group (reused; no allocation once warm).
struct TargetBuffer {
  std::vector<float> tx, ty, tz, ax, ay, az, pot;
  std::vector<std::uint32_t> self;
  void resize(std::size_t n) {
    for (auto* v : {&tx, &ty, &tz, &ax, &ay, &az, &pot}) v->resize(n);
    self.resize(n);
  }
};

// What the walk reads of a node, packed in one cache line (the Octree's arrays are separate).
struct alignas(64) WalkNode {
  double cx, cy, cz;  // centre of mass
  double safe2;       // (sqrt(3) side / 2 + delta)^2: closer groups must open the node
  double open2;       // (side / theta)^2 (geometric criterion)
  float side;         // cell side in units of the root's side (Scales)
  float mass;         // total mass in units of the root's (single precision, for the lists)
  std::int32_t first_child;
  std::uint32_t begin, end;
  std::uint8_t n_child;
};

static_assert(sizeof(WalkNode) == 64, "a walk node must fill exactly one cache line");

// The units of the single-precision interaction lists: the root cell's side L and the total mass
// M. Positions, masses, quadrupoles and softening enter the kernels divided by L, M and M L^2,
// and the results are scaled back by G M / L^2 (accelerations) and G M / L (potentials), so that
// no unit system overflows or underflows single precision (issue 14: a galaxy in cgs units).
struct Scales {
  double L = 1, M = 1;
  double inv_L = 1, inv_M = 1;
};

Scales tree_scales(const Octree& t) {
  Scales s;
  if (t.n_nodes() == 0) return s;
  const double side = 2.0 * t.half[0];
  if (side > 0 && std::isfinite(side)) s.L = side;
  if (t.mass[0] > 0 && std::isfinite(t.mass[0])) s.M = t.mass[0];
  s.inv_L = 1.0 / s.L;
  s.inv_M = 1.0 / s.M;
  return s;
}

std::vector<WalkNode> walk_nodes(const Octree& t, double theta, const Scales& sc) {
  const std::size_t n = t.n_nodes();
  std::vector<WalkNode> w(n);
  const double sqrt3 = std::sqrt(3.0);
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const double side = 2.0 * t.half[i];
    const double safe = sqrt3 * t.half[i] + t.delta[i];
    w[i] = {t.cx[i],
            t.cy[i],
            t.cz[i],
            safe * safe,
            side * side / (theta * theta),
            static_cast<float>(side * sc.inv_L),
            static_cast<float>(t.mass[i] * sc.inv_M),
            t.first_child[i],
            t.begin[i],
            t.end[i],
            t.n_child[i]};
  }
  return w;
}

// Everything the walk of one call shares (read-only during the walk).
struct WalkSetup {
  const WalkNode* nodes;
  const Octree* src;
  const Octree* tgt;
  bool same;
  bool periodic;
  double L;
  double cut_size;
  bool quadrupole;
  Opening opening;
  double theta_inv;
  double tol_over_G;       // relative criterion: M s^2 / d^4 <= (alpha / G) |a_old|
  kernel::Softening soft;  // in units of sc.L
  double G;
  Scales sc;
};

double nearest_shift(double d, double L) {
  return L * std::nearbyint(d / L);
}

// Walks the source tree for one group and fills the interaction lists. Distances are compared
// squared (no square root per node); the periodic variant carries an image shift per stack entry.
template <bool kPeriodic>
void walk_group(const WalkSetup& w, const Group& g, double amin, kernel::Lists& lists,
                std::vector<StackEntry>& stack) {
  const Octree& t = *w.src;
  const WalkNode* nodes = w.nodes;
  lists.clear();
  stack.clear();
  stack.push_back({0, !kPeriodic, 0, 0, 0});
  const double tol = w.tol_over_G * amin;
  const bool geometric = w.opening == Opening::Geometric;
  while (!stack.empty()) {
    StackEntry e = stack.back();
    stack.pop_back();
    const WalkNode& nd = nodes[e.node];
    if constexpr (kPeriodic) {
      if (!e.fixed && nd.side * w.sc.L <= w.cut_size) {
        e.sx = nearest_shift(nd.cx - g.gx, w.L);
        e.sy = nearest_shift(nd.cy - g.gy, w.L);
        e.sz = nearest_shift(nd.cz - g.gz, w.L);
        e.fixed = true;
      }
    }
    const double dx = nd.cx - e.sx - g.gx, dy = nd.cy - e.sy - g.gy, dz = nd.cz - e.sz - g.gz;
    bool accept = false;
    if (!kPeriodic || e.fixed) {
      // Distance from the centre of mass to the nearest point of the group's bounding box: the
      // criterion then holds for every target of the group. Safety: the group must lie outside
      // the sphere around the centre of mass that contains the whole cell.
      const double ex = std::max(0.0, std::abs(dx) - g.hx);
      const double ey = std::max(0.0, std::abs(dy) - g.hy);
      const double ez = std::max(0.0, std::abs(dz) - g.hz);
      const double d2 = ex * ex + ey * ey + ez * ez;
      if (d2 > nd.safe2) {
        const double side = nd.side * w.sc.L;
        accept = geometric ? d2 > nd.open2
                           : static_cast<double>(nd.mass) * w.sc.M * side * side <= tol * d2 * d2;
      }
    }
    if (accept) {
      const double il = w.sc.inv_L;
      lists.add_cell(static_cast<float>(dx * il), static_cast<float>(dy * il),
                     static_cast<float>(dz * il), nd.mass, t.quadf[e.node].data());
    } else if (nd.first_child < 0) {
      for (std::uint32_t j = nd.begin; j < nd.end; ++j) {
        double px = t.x[j] - g.gx, py = t.y[j] - g.gy, pz = t.z[j] - g.gz;
        if constexpr (kPeriodic) {
          if (e.fixed) {
            px -= e.sx;
            py -= e.sy;
            pz -= e.sz;
          } else {
            px -= nearest_shift(px, w.L);
            py -= nearest_shift(py, w.L);
            pz -= nearest_shift(pz, w.L);
          }
        }
        const double il = w.sc.inv_L;
        lists.add_particle(static_cast<float>(px * il), static_cast<float>(py * il),
                           static_cast<float>(pz * il), static_cast<float>(t.m[j] * w.sc.inv_M), j);
      }
    } else {
      const std::uint32_t f = static_cast<std::uint32_t>(nd.first_child);
      for (std::uint32_t c = f + nd.n_child; c-- > f;)
        stack.push_back({c, e.fixed, e.sx, e.sy, e.sz});
    }
  }
}

// The cut-level entries of the Ewald correction, in tree order.
std::vector<CutEntry> cut_entries(const Octree& t, double cut_size) {
  std::vector<CutEntry> out;
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    if (2.0 * t.half[i] <= cut_size) {
      // M2 = (Q + tr(M2) I) / 3 from the traceless quadrupole and the trace.
      const auto& q = t.quad[i];
      const double tr = t.trace2[i];
      out.push_back(
          {t.cx[i],
           t.cy[i],
           t.cz[i],
           t.mass[i],
           {(q[0] + tr) / 3, q[1] / 3, q[2] / 3, (q[3] + tr) / 3, q[4] / 3, (q[5] + tr) / 3}});
    } else if (t.leaf(i)) {
      for (std::uint32_t j = t.begin[i]; j < t.end[i]; ++j)
        out.push_back({t.x[j], t.y[j], t.z[j], t.m[j], {}});
    } else {
      const std::uint32_t f = static_cast<std::uint32_t>(t.first_child[i]);
      for (std::uint32_t c = f + t.n_child[i]; c-- > f;) stack.push_back(c);
    }
  }
  return out;
}

// Correction at one point r0 from all cut entries: potential (with the entries' second moments),
// force and force gradient, in unit-box units times mass.
struct CorrectionSum {
  double pot = 0, f[3] = {0, 0, 0}, J[6] = {0, 0, 0, 0, 0, 0};
};

CorrectionSum correction_at(const EwaldTable& table, const std::vector<CutEntry>& cut, double px,
                            double py, double pz, double L) {
  CorrectionSum c;
  const double invL = 1.0 / L;
  for (const auto& e : cut) {
    double r[3] = {px - e.x, py - e.y, pz - e.z};  // target - source
    for (double& v : r) v -= nearest_shift(v, L);
    const EwaldValue v = table.correction({r[0] * invL, r[1] * invL, r[2] * invL});
    // Second-order term of the potential: (1/2) M2 : grad grad phi = -(1/2) M2 : J.
    const auto& m2 = e.M2;
    const double m2J = m2[0] * v.J[0] + m2[3] * v.J[3] + m2[5] * v.J[5] +
                       2.0 * (m2[1] * v.J[1] + m2[2] * v.J[2] + m2[4] * v.J[4]);
    c.pot += e.m * v.pot - 0.5 * m2J * invL * invL;
    for (int a = 0; a < 3; ++a) c.f[a] += e.m * v.f[a];
    for (int a = 0; a < 6; ++a) c.J[a] += e.m * v.J[a];
  }
  return c;
}

// Ewald correction of one group: value, force and gradient at the group centre, summed over the
// cut entries, then expanded to second order (potential) / first order (force) to each target.
// (Groups are kept narrow for this: see split_wide_groups.)
void ewald_group(const EwaldTable& table, const std::vector<CutEntry>& cut, const Group& g,
                 double L, double G, const Octree& tt, const Targets& out) {
  const double invL = 1.0 / L;
  const double sp = G * invL, sf = G * invL * invL;
  const CorrectionSum c = correction_at(table, cut, g.gx, g.gy, g.gz, L);
  const double* f = c.f;
  const double* J = c.J;
  for (std::uint32_t k = g.begin; k < g.end; ++k) {
    const double d[3] = {(tt.x[k] - g.gx) * invL, (tt.y[k] - g.gy) * invL, (tt.z[k] - g.gz) * invL};
    const double Jd[3] = {J[0] * d[0] + J[1] * d[1] + J[2] * d[2],
                          J[1] * d[0] + J[3] * d[1] + J[4] * d[2],
                          J[2] * d[0] + J[4] * d[1] + J[5] * d[2]};
    const double fd = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    const double dJd = d[0] * Jd[0] + d[1] * Jd[1] + d[2] * Jd[2];
    const std::uint32_t o = tt.index[k];
    out.ax[o] += sf * (f[0] + Jd[0]);
    out.ay[o] += sf * (f[1] + Jd[1]);
    out.az[o] += sf * (f[2] + Jd[2]);
    out.pot[o] += sp * (c.pot - fd - 0.5 * dJd);
  }
}

}  // namespace

void TreeSolver::compute(const Sources& s, const Targets& t) const {
  stats_ = TreeStats{};
  if (t.n == 0) return;
  const bool periodic = p_.box > 0;
  const double t0 = wall_seconds();
  Octree src;
  std::array<double, 3> lo{};
  double size = 0;
  if (periodic) {
    lo = {0, 0, 0};
    size = p_.box;
  } else {
    bounding_cube(s.x, s.y, s.z, s.n, lo, size);
  }
  if (s.n > 0) build_octree(src, s.x, s.y, s.z, s.m, s.n, lo, size, p_.leaf_size);
  // Targets: the source tree itself, or a tree of the target points (unit masses) for grouping.
  Octree tgt_own;
  const Octree* tgt = &src;
  if (!t.same_as_sources || s.n == 0) {
    std::vector<double> ones(t.n, 1.0);
    Sources ts{t.x, t.y, t.z, ones.data(), t.n};
    std::array<double, 3> tlo{};
    double tsize = 0;
    bounding_cube(t.x, t.y, t.z, t.n, tlo, tsize);
    build_octree(tgt_own, ts.x, ts.y, ts.z, ts.m, ts.n, tlo, tsize, p_.leaf_size);
    tgt = &tgt_own;
  }
  // Groups: subtrees of at most group_size targets; in a periodic box also narrower than
  // kTaylorRadius L (descending further where needed; wide leaves are halved, push_narrow).
  std::vector<Group> groups;
  {
    const double limit =
        periodic ? kTaylorRadius * p_.box : std::numeric_limits<double>::infinity();
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
      const std::uint32_t node = stack.back();
      stack.pop_back();
      const std::uint32_t count = tgt->end[node] - tgt->begin[node];
      if (count > static_cast<std::uint32_t>(p_.group_size) && !tgt->leaf(node)) {
        const std::uint32_t f = static_cast<std::uint32_t>(tgt->first_child[node]);
        for (std::uint32_t c = f + tgt->n_child[node]; c-- > f;) stack.push_back(c);
        continue;
      }
      const Group g = group_geometry(*tgt, node);
      if (g.radius <= limit || count == 1) {
        groups.push_back(g);
      } else if (!tgt->leaf(node)) {
        const std::uint32_t f = static_cast<std::uint32_t>(tgt->first_child[node]);
        for (std::uint32_t c = f + tgt->n_child[node]; c-- > f;) stack.push_back(c);
      } else {
        push_narrow(*tgt, g.begin, g.end, limit, groups);
      }
    }
  }
  const std::vector<CutEntry> cut =
      periodic && s.n > 0 ? cut_entries(src, p_.ewald_cut * p_.box) : std::vector<CutEntry>{};
  const double t1 = wall_seconds();
  stats_.build_s = t1 - t0;
  stats_.nodes = src.n_nodes();
  stats_.groups = groups.size();

  if (s.n == 0) {
    for (std::size_t i = 0; i < t.n; ++i) t.ax[i] = t.ay[i] = t.az[i] = t.pot[i] = 0.0;
    return;
  }

  const Scales sc = tree_scales(src);
  // Single precision spans the root cell down to the softening only within a range: below
  // 1e-10 of the root's side (squared 1e-20, cubed 1e-30) a close pair's 1 / r^3 nears the float
  // limits. Such a spread (a particle escaped far away) needs the double-precision direct sum.
  if (p_.softening > 0 && p_.softening < kMinSofteningOverRoot * sc.L)
    throw RunError(fmt::format(
        "tree gravity: the particles span a cube of side {:.3g}, {:.3g} times gravity.softening "
        "= {:.3g}: beyond the single-precision tree's range of {:.0g} (a particle far from the "
        "others?); use gravity.method: direct, or remove the outlying particles",
        sc.L, sc.L / p_.softening, p_.softening, 1.0 / kMinSofteningOverRoot));
  const std::vector<WalkNode> wnodes = walk_nodes(src, p_.opening_angle, sc);
  WalkSetup w{wnodes.data(),
              &src,
              tgt,
              t.same_as_sources,
              periodic,
              p_.box,
              periodic ? p_.ewald_cut * p_.box : std::numeric_limits<double>::infinity(),
              p_.quadrupole,
              p_.opening,
              1.0 / p_.opening_angle,
              p_.tolerance / p_.G,
              kernel::Softening{
                  p_.spline, static_cast<float>(p_.softening * p_.softening * sc.inv_L * sc.inv_L),
                  static_cast<float>(kSplineFactor * p_.softening * sc.inv_L)},
              p_.G,
              sc};
  // The relative criterion needs previous accelerations: without them, a geometric pass first.
  const bool first_pass = p_.opening == Opening::Relative && !t.previous_valid;
  std::uint64_t n_cell = 0, n_part = 0;
  double t_ewald = 0;  // summed over threads
  const std::ptrdiff_t ng = static_cast<std::ptrdiff_t>(groups.size());
  for (int pass = first_pass ? 0 : 1; pass < 2; ++pass) {
    WalkSetup wp = w;
    if (pass == 0) wp.opening = Opening::Geometric;
#pragma omp parallel reduction(+ : n_cell, n_part, t_ewald) if (ng > 4)
    {
      kernel::Lists lists;
      std::vector<StackEntry> stack;
      TargetBuffer buf;
#pragma omp for schedule(dynamic, 4)
      for (std::ptrdiff_t gi = 0; gi < ng; ++gi) {
        const Group& g = groups[gi];
        double amin = std::numeric_limits<double>::infinity();
        if (wp.opening == Opening::Relative) {
          for (std::uint32_t k = g.begin; k < g.end; ++k) {
            const std::uint32_t o = tgt->index[k];
            amin = std::min(amin,
                            std::sqrt(t.ax[o] * t.ax[o] + t.ay[o] * t.ay[o] + t.az[o] * t.az[o]));
          }
        }
        if (periodic)
          walk_group<true>(wp, g, amin, lists, stack);
        else
          walk_group<false>(wp, g, amin, lists, stack);
        const std::size_t nt = g.end - g.begin;
        buf.resize(nt);
        for (std::size_t k = 0; k < nt; ++k) {
          const std::uint32_t kk = g.begin + static_cast<std::uint32_t>(k);
          buf.tx[k] = static_cast<float>((tgt->x[kk] - g.gx) * sc.inv_L);
          buf.ty[k] = static_cast<float>((tgt->y[kk] - g.gy) * sc.inv_L);
          buf.tz[k] = static_cast<float>((tgt->z[kk] - g.gz) * sc.inv_L);
          buf.self[k] = t.same_as_sources ? kk : std::numeric_limits<std::uint32_t>::max();
        }
        kernel::group_kernel(lists, buf.tx.data(), buf.ty.data(), buf.tz.data(), buf.self.data(),
                             nt, wp.soft, wp.quadrupole, buf.ax.data(), buf.ay.data(),
                             buf.az.data(), buf.pot.data());
        const double ga = wp.G * sc.M * sc.inv_L * sc.inv_L, gp = wp.G * sc.M * sc.inv_L;
        for (std::size_t k = 0; k < nt; ++k) {
          const std::uint32_t o = tgt->index[g.begin + k];
          t.ax[o] = ga * buf.ax[k];
          t.ay[o] = ga * buf.ay[k];
          t.az[o] = ga * buf.az[k];
          t.pot[o] = gp * buf.pot[k];
        }
        n_cell += static_cast<std::uint64_t>(g.end - g.begin) * lists.n_cells();
        n_part += static_cast<std::uint64_t>(g.end - g.begin) * lists.n_particles();
        if (periodic) {
          const double te = wall_seconds();
          ewald_group(*ewald_, cut, g, p_.box, p_.G, *tgt, t);
          t_ewald += wall_seconds() - te;
        }
      }
    }
  }
  const double t2 = wall_seconds();
  stats_.walk_s = t2 - t1;
  stats_.ewald_s = t_ewald / std::max(1, omp_get_max_threads());
  stats_.cell_interactions = n_cell;
  stats_.particle_interactions = n_part;
}

}  // namespace multizoom::gravity
