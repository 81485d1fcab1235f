#include "multizoom/sph/density.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "gas_tree.hpp"
#include "neighbour_groups.hpp"
#include "pair_loops.hpp"

namespace multizoom::sph {

namespace {

// Each target's density pair list first reaches kTargetReach times its starting H (where it has
// one): H rarely grows by more than 2 % in a step, and the shorter list (about 50 entries at 48
// neighbours instead of 70 at the group's radius) makes each Newton step cheaper. Measured at
// 1e6 particles, 48 neighbours, one thread, interleaved: 1.01-1.02 -5 % per step, 1.03-1.06 less.
constexpr double kTargetReach = 1.02;

// Kernel-weighted neighbour number and its derivative with respect to H, and the density, for a
// point at (x, y, z) with support H.
struct Sums {
  double n = 0, dn = 0, rho = 0;
  std::size_t count = 0;
};

Sums sums(const Octree& t, const std::vector<double>& mass_sorted, const Periodicity& per,
          KernelType k, double x, double y, double z, double H, std::vector<std::uint32_t>& stack) {
  Sums s;
  const double c = 4.0 / 3.0 * std::numbers::pi * kernel_sigma(k);  // N = c sum w(q)
  const double invH = 1.0 / H;
  double sw = 0, sdw = 0, rho = 0;
  s.count = for_each_within(t, per, x, y, z, H, stack, [&](std::uint32_t j, double r2) {
    const double q = std::sqrt(r2) * invH;
    const double w = kernel_w(k, q);
    sw += w;
    sdw += -kernel_dw(k, q) * q;  // dN/dH = c sum (-w'(q)) q / H
    rho += mass_sorted[j] * w;
  });
  s.n = c * sw;
  s.dn = c * sdw * invH;
  s.rho = kernel_sigma(k) * invH * invH * invH * rho;
  return s;
}

// From kernel sums over a candidate list to Sums.
Sums to_sums(const KernelSums& k, KernelType kt, double H) {
  const double c = 4.0 / 3.0 * std::numbers::pi * kernel_sigma(kt);
  const double invH = 1.0 / H;
  return {c * k.w, c * k.dwq * invH, kernel_sigma(kt) * invH * invH * invH * k.mw, k.count};
}

// The bracketed Newton iteration for H solving N(H) = target, starting from H, never above hmax.
// `sums(H)` evaluates; it may set `abort` (the caller's candidate list is too short for H), which
// stops the iteration at once. Returns the number of evaluations; `ok` when converged.
template <class SumsFn>
int solve_h(double& H, double hmax, const DensityParams& prm, SumsFn&& sums, Sums& s, bool& ok,
            const bool& abort) {
  const double target = prm.neighbours;
  double lo_h = 0, hi_h = hmax;  // bracket of the root of N(H) = target
  int it = 0;
  ok = false;
  for (; it < prm.max_iterations; ++it) {
    s = sums(H);
    if (abort) return it + 1;
    const double err = s.n / target - 1.0;
    if (std::abs(err) <= prm.tolerance) {
      ok = true;
      break;
    }
    if (err < 0)
      lo_h = std::max(lo_h, H);
    else
      hi_h = std::min(hi_h, H);
    // Newton step, kept inside the bracket (bisection, or growth by 2 while unbounded).
    double next = s.dn > 0 ? H - (s.n - target) / s.dn : (err < 0 ? 2 * H : 0.5 * H);
    const double top = std::isfinite(hi_h) ? hi_h : 4 * H;
    if (!(next > lo_h && next < top)) next = std::isfinite(hi_h) ? 0.5 * (lo_h + hi_h) : 2 * H;
    if (next == H) break;
    H = next;
  }
  if (!ok) s = sums(H);
  return it + 1;
}

// Velocity divergence and |curl| at a point with support H, velocity v and density rho.
void velocity_gradients(const Octree& t, const std::vector<double>& vx,
                        const std::vector<double>& vy, const std::vector<double>& vz,
                        const Periodicity& per, KernelType k, double x, double y, double z,
                        const std::array<double, 3>& v, double H, double rho,
                        std::vector<std::uint32_t>& stack, double& div, double& curl) {
  double d = 0, cx = 0, cy = 0, cz = 0;
  for_each_within(t, per, x, y, z, H, stack, [&](std::uint32_t j, double r2) {
    if (r2 == 0.0) return;
    const double r = std::sqrt(r2);
    // grad_i W = dW/dr (x_i - x_j) / r; the tree gives x_j - x_i.
    const double g = -kernel_dWdr(k, r, H) / r * t.m[j];
    const double dx = per.wrap(t.x[j] - x, 0) * g, dy = per.wrap(t.y[j] - y, 1) * g,
                 dz = per.wrap(t.z[j] - z, 2) * g;
    const double ux = v[0] - vx[j], uy = v[1] - vy[j], uz = v[2] - vz[j];
    d -= ux * dx + uy * dy + uz * dz;
    cx += uy * dz - uz * dy;
    cy += uz * dx - ux * dz;
    cz += ux * dy - uy * dx;
  });
  div = d / rho;
  curl = std::sqrt(cx * cx + cy * cy + cz * cz) / rho;
}

}  // namespace

DensityStats compute_density(Particles& p, const Particles& ghosts, const Periodicity& per,
                             const DensityParams& prm, VelocityGradients* grad) {
  const GasTree gt(p, ghosts, per);
  return density_on_tree(gt, p, ghosts, per, prm, grad);
}

DensityStats density_on_tree(const GasTree& gt, Particles& p, const Particles& ghosts,
                             const Periodicity& per, const DensityParams& prm,
                             VelocityGradients* grad) {
  DensityStats st;
  const std::vector<std::size_t>& gas = gt.gas;
  if (grad) {
    grad->div.assign(p.size(), 0.0);
    grad->curl.assign(p.size(), 0.0);
  }
  if (gas.empty()) return st;
  const Octree& t = gt.tree;
  const double size = t.size;
  // Velocities in tree order, for the gradients.
  std::vector<double> tvx, tvy, tvz;
  if (grad) {
    const std::size_t nm = t.index.size();
    tvx.resize(nm);
    tvy.resize(nm);
    tvz.resize(nm);
    for (std::size_t j = 0; j < nm; ++j) {
      const auto [src, i] = gt.member(p, ghosts, t.index[j]);
      const bool own = !gt.is_ghost(t.index[j]);
      tvx[j] = own ? gt.kin.vx[i] : src->vx[i];
      tvy[j] = own ? gt.kin.vy[i] : src->vy[i];
      tvz[j] = own ? gt.kin.vz[i] : src->vz[i];
    }
  }

  // Starting guess where none is given: the radius holding `neighbours` particles at the mean
  // density of the tree's root volume.
  const double volume =
      GasTree::fully_periodic(per) ? per.box[0] * per.box[1] * per.box[2] : size * size * size;
  const double h0 = std::cbrt(3.0 * prm.neighbours * volume /
                              (4.0 * std::numbers::pi * static_cast<double>(t.index.size())));
  double hmax = INFINITY;
  for (int a = 0; a < 3; ++a)
    if (per.box[a] > 0) hmax = std::min(hmax, 0.5 * per.box[a] * (1 - 1e-12));

  // Groups of targets share one candidate list of radius R = 1.08 max H_start. Each target
  // iterates on its pair list within kTargetReach H_start (R on a cold start); one whose H grows
  // past it is redone on the list within R; one that needs H > R (rare: a large change of H, or a
  // cold start) is redone with per-target tree queries, as is every target of a group whose list
  // cannot use one image per leaf.
  const std::vector<TargetRange> groups = target_groups(t, kGroupSize);
  const std::vector<WalkCell> cells = walk_cells(t);
  const std::ptrdiff_t ng = static_cast<std::ptrdiff_t>(groups.size());
  int max_it = 0;
  std::size_t bad = 0, slow = 0, widened = 0;
  double count_sum = 0, it_sum = 0;
#pragma omp parallel reduction(max : max_it) reduction(+ : bad, count_sum, it_sum, slow, widened)
  {
    std::vector<std::uint32_t> stack;
    Candidates cand;
    std::vector<double> lr2, lm;
    std::vector<std::uint32_t> sel;
    std::vector<PosMass> pm;  // the candidates' positions and masses, one record each
#pragma omp for schedule(dynamic, kGroupChunk)
    for (std::ptrdiff_t g = 0; g < ng; ++g) {
      const auto grp = groups[static_cast<std::size_t>(g)];
      auto start_h = [&](std::size_t i) {
        return p.hsml[i] > 0 ? std::min(p.hsml[i], hmax) : std::min(h0, hmax);
      };
      double R = 0;
      for (std::uint32_t j = grp.begin; j < grp.end; ++j)
        if (!gt.is_ghost(t.index[j])) R = std::max(R, start_h(gas[t.index[j]]));
      if (R == 0) continue;  // ghosts only
      R = std::min(1.08 * R, hmax);
      const GroupBox box = group_box(t, grp);
      const bool fast = gather(
          t, cells, per, box, [R](const WalkCell&) { return R; }, stack, cand);
      sel.resize(cand.n + kSelectPad);
      if (pm.size() < cand.n) pm.resize(2 * cand.n);
      pack_positions(cand.x.data(), cand.y.data(), cand.z.data(), cand.m.data(), cand.n, pm.data());
      lr2.resize(cand.n + kPairPad);
      lm.resize(cand.n + kPairPad);
      for (std::uint32_t j = grp.begin; j < grp.end; ++j) {
        if (gt.is_ghost(t.index[j])) continue;
        const std::size_t i = gas[t.index[j]];
        double H = start_h(i);
        Sums s;
        bool ok = false, abort = false;
        int it = 0;
        if (fast) {
          const double xa = t.x[j] - box.c[0], ya = t.y[j] - box.c[1], za = t.z[j] - box.c[2];
          // The pair list within radius `reach` (<= R) of this target, and the iteration on it.
          auto solve_within = [&](double reach) {
            // A superset of the candidates within reach (single precision); the sums test r < H
            // exactly.
            const std::size_t ns =
                select_within(cand.fx.data(), cand.fy.data(), cand.fz.data(), nullptr, cand.n,
                              static_cast<float>(xa), static_cast<float>(ya),
                              static_cast<float>(za), 0.0f, static_cast<float>(reach), sel.data());
            // Padded with never-interacting entries to whole vectors (pair_loops.hpp).
            const std::size_t np =
                pair_list(pm.data(), sel.data(), ns, xa, ya, za, lr2.data(), lm.data());
            auto listed = [&](double h) {
              if (h > reach) {
                abort = true;
                return Sums{};
              }
              return to_sums(density_sums(prm.kernel, lr2.data(), lm.data(), np, h), prm.kernel, h);
            };
            H = start_h(i);
            abort = false;
            return solve_h(H, hmax, prm, listed, s, ok, abort);
          };
          // First the target's own reach (most smoothing lengths change little from one step to
          // the next), then the group's, where H grew past it.
          const double own = p.hsml[i] > 0 ? std::min(kTargetReach * H, R) : R;
          it = solve_within(own);
          if (abort && own < R) {
            ++widened;
            it = solve_within(R);
          }
        }
        if (!fast || abort) {
          ++slow;
          abort = false;
          H = start_h(i);
          auto queried = [&](double h) {
            return sums(t, t.m, per, prm.kernel, p.x[i], p.y[i], p.z[i], h, stack);
          };
          it = solve_h(H, hmax, prm, queried, s, ok, abort);
        }
        if (!ok) ++bad;
        max_it = std::max(max_it, it);
        it_sum += it;
        p.hsml[i] = H;
        p.rho[i] = s.rho;
        count_sum += static_cast<double>(s.count);
        if (grad)
          velocity_gradients(t, tvx, tvy, tvz, per, prm.kernel, p.x[i], p.y[i], p.z[i],
                             {gt.kin.vx[i], gt.kin.vy[i], gt.kin.vz[i]}, H, s.rho, stack,
                             grad->div[i], grad->curl[i]);
      }
    }
  }
  st.per_target_queries = slow;
  st.widened_lists = widened;
  st.max_iterations_used = max_it;
  st.not_converged = bad;
  st.mean_neighbours = count_sum / static_cast<double>(gas.size());
  st.mean_iterations = it_sum / static_cast<double>(gas.size());
  return st;
}

double brute_density(const Particles& p, const Periodicity& per, KernelType k, std::size_t i,
                     double H) {
  double rho = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.type[j] != static_cast<std::uint8_t>(Species::Gas)) continue;
    const double dx = per.wrap(p.x[j] - p.x[i], 0), dy = per.wrap(p.y[j] - p.y[i], 1),
                 dz = per.wrap(p.z[j] - p.z[i], 2);
    rho += p.mass[j] * kernel_W(k, std::sqrt(dx * dx + dy * dy + dz * dz), H);
  }
  return rho;
}

}  // namespace multizoom::sph
