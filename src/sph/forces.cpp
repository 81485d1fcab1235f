#include "multizoom/sph/forces.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "gas_tree.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/sph/density.hpp"
#include "neighbour_groups.hpp"
#include "pair_loops.hpp"

namespace multizoom::sph {

ComovingFactors comoving_factors(double a, double hubble, double gamma) {
  ComovingFactors f;
  f.enabled = true;
  f.hubble_a2 = a * a * hubble;
  f.fac_mu = std::pow(a, 1.5 * (gamma - 1.0)) / a;
  return f;
}

ForceStats compute_forces(const Particles& p, const Periodicity& per, const ForceParams& prm,
                          std::vector<double>& hax, std::vector<double>& hay,
                          std::vector<double>& haz, std::vector<double>& dudt) {
  return compute_forces(p, Particles{}, per, prm, nullptr, hax, hay, haz, dudt);
}

ForceStats compute_forces(const Particles& p, const Particles& ghosts, const Periodicity& per,
                          const ForceParams& prm, const VelocityGradients* grad,
                          std::vector<double>& hax, std::vector<double>& hay,
                          std::vector<double>& haz, std::vector<double>& dudt) {
  const GasTree gt(p, ghosts, per);
  Scratch scratch;
  return forces_on_tree(gt, p, ghosts, per, prm, grad, hax, hay, haz, dudt, scratch);
}

ForceStats forces_on_tree(const GasTree& gt, const Particles& p, const Particles& ghosts,
                          const Periodicity& per, const ForceParams& prm,
                          const VelocityGradients* grad, std::vector<double>& hax,
                          std::vector<double>& hay, std::vector<double>& haz,
                          std::vector<double>& dudt, Scratch& scratch, double* h_over_vsig) {
  ForceStats out;
  const std::size_t n_all = p.size();
  for (auto* v : {&hax, &hay, &haz, &dudt}) v->assign(n_all, 0.0);
  const std::vector<std::size_t>& gas = gt.gas;
  if (gas.empty()) return out;
  if (prm.balsara && (!grad || grad->div.size() != n_all))
    throw std::logic_error("sph::compute_forces: the Balsara switch needs the velocity gradients");
  const Octree& t = gt.tree;
  const std::size_t n = t.index.size();  // gas and ghosts
  // Per-particle state in tree order, one cache line each, and entry n: a sentinel that never
  // interacts (no H, no pressure; the padding of each pair list points to it). Filled in parallel
  // (no serial zeroing first).
  ForceState* const S = scratch.get<ForceState>(n + 1);
  S[n] = ForceState{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
  std::unique_ptr<std::uint8_t[]> ghost_buf(new std::uint8_t[n]);
  std::uint8_t* const ghost = ghost_buf.get();
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
  for (std::ptrdiff_t js = 0; js < sn; ++js) {
    const std::size_t j = static_cast<std::size_t>(js);
    const auto [src, i] = gt.member(p, ghosts, t.index[j]);
    ghost[j] = gt.is_ghost(t.index[j]);
    const bool own = !ghost[j];
    ForceState& s = S[j];
    s.H = src->hsml[i];
    s.rho = src->rho[i];
    const double P = (prm.gamma - 1.0) * src->rho[i] * (own ? gt.kin.u[i] : src->u[i]);
    s.c = std::sqrt(prm.gamma * P / src->rho[i]);
    s.pr = P / (src->rho[i] * src->rho[i]);
    s.vx = own ? gt.kin.vx[i] : src->vx[i];
    s.vy = own ? gt.kin.vy[i] : src->vy[i];
    s.vz = own ? gt.kin.vz[i] : src->vz[i];
    s.fb = 1.0;
    if (prm.balsara && !ghost[j]) {
      const double dv = std::abs(grad->div[i]);
      s.fb = dv / (dv + grad->curl[i] + 1e-4 * s.c / (0.5 * s.H) + 1e-300);
    }
  }
  // Leaves in parallel, then the internal nodes bottom-up (a reverse sweep: children follow
  // their parents in the node order).
  std::vector<double> hmax(t.n_nodes(), 0.0);
  const std::ptrdiff_t nn = static_cast<std::ptrdiff_t>(t.n_nodes());
#pragma omp parallel for schedule(static) if (nn > kParallelThreshold)
  for (std::ptrdiff_t is = 0; is < nn; ++is) {
    const std::size_t i = static_cast<std::size_t>(is);
    if (t.leaf(i))
      for (std::uint32_t j = t.begin[i]; j < t.end[i]; ++j) hmax[i] = std::max(hmax[i], S[j].H);
  }
  for (std::size_t i = t.n_nodes(); i-- > 0;) {
    if (t.leaf(i)) continue;
    const std::size_t f = static_cast<std::size_t>(t.first_child[i]);
    for (std::size_t k = f; k < f + t.n_child[i]; ++k) hmax[i] = std::max(hmax[i], hmax[k]);
  }
  // The per-target tree walk: the reference path, used for groups whose candidate list cannot
  // use one periodic image per leaf (tiny periodic boxes).
  const bool asym = prm.energy == EnergyEquation::Asymmetric;
  const ComovingFactors& cf = prm.comoving;
  const bool co = cf.enabled;
  auto walk_one = [&](std::size_t a, std::vector<std::uint32_t>& stack) {
    double ax = 0, ay = 0, az = 0, du = 0, vsig = S[a].c;
    stack.clear();
    stack.push_back(0);
    while (!stack.empty()) {
      const std::uint32_t node = stack.back();
      stack.pop_back();
      // A pair interacts when r < (H_a + H_b) / 2 <= (H_a + hmax) / 2.
      const double reach = 0.5 * (S[a].H + hmax[node]);
      const double ex = std::max(0.0, std::abs(per.wrap(t.x[a] - t.gx[node], 0)) - t.half[node]);
      const double ey = std::max(0.0, std::abs(per.wrap(t.y[a] - t.gy[node], 1)) - t.half[node]);
      const double ez = std::max(0.0, std::abs(per.wrap(t.z[a] - t.gz[node], 2)) - t.half[node]);
      if (ex * ex + ey * ey + ez * ez >= reach * reach) continue;
      if (!t.leaf(node)) {
        const std::uint32_t f = static_cast<std::uint32_t>(t.first_child[node]);
        for (std::uint32_t k = f + t.n_child[node]; k-- > f;) stack.push_back(k);
        continue;
      }
      for (std::uint32_t b = t.begin[node]; b < t.end[node]; ++b) {
        if (b == a) continue;
        const double dx = per.wrap(t.x[a] - t.x[b], 0), dy = per.wrap(t.y[a] - t.y[b], 1),
                     dz = per.wrap(t.z[a] - t.z[b], 2);
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double Hab = 0.5 * (S[a].H + S[b].H);
        if (r2 >= Hab * Hab || r2 == 0.0) continue;
        const double r = std::sqrt(r2);
        const double dvx = S[a].vx - S[b].vx, dvy = S[a].vy - S[b].vy, dvz = S[a].vz - S[b].vz;
        const double vr = dvx * dx + dvy * dy + dvz * dz;
        // Comoving runs: the viscosity sees the Hubble flow (forces.hpp).
        const double vrc = co ? vr + cf.hubble_a2 * r2 : vr;
        double visc = 0;
        if (vrc < 0) {
          const double h = 0.5 * Hab;
          double mu = h * vrc / (r2 + 0.01 * h * h);
          if (co) mu *= cf.fac_mu;
          const double cab = 0.5 * (S[a].c + S[b].c);
          const double rhoab = 0.5 * (S[a].rho + S[b].rho);
          visc = (-prm.alpha * cab * mu + prm.beta * mu * mu) / rhoab * 0.5 * (S[a].fb + S[b].fb);
        }
        const double vsr = co ? cf.fac_mu * vrc : vr;
        vsig = std::max(vsig, S[a].c + S[b].c - 3.0 * std::min(0.0, vsr / r));
        // grad_a W = dW/dr r_ab / r.
        const double g = kernel_dWdr(prm.kernel, r, Hab) / r;
        const double f = t.m[b] * (S[a].pr + S[b].pr + visc) * g;
        ax -= f * dx;
        ay -= f * dy;
        az -= f * dz;
        if (co)
          du += asym ? t.m[b] * g * (S[a].pr * vr + 0.5 * visc * vrc)
                     : 0.5 * t.m[b] * g * ((S[a].pr + S[b].pr) * vr + visc * vrc);
        else
          du += asym ? t.m[b] * (S[a].pr + 0.5 * visc) * g * vr : 0.5 * f * vr;
      }
    }
    return ForceSums{ax, ay, az, du, vsig};
  };

  const std::vector<TargetRange> groups = target_groups(t, kGroupSize);
  std::vector<WalkCell> cells = walk_cells(t);
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k].hmax = hmax[k];
  const std::ptrdiff_t ng = static_cast<std::ptrdiff_t>(groups.size());
  double min_dt = INFINITY;
#pragma omp parallel reduction(min : min_dt)
  {
    std::vector<std::uint32_t> stack;
    Candidates cand;
    std::vector<float> bHf;  // candidates' H for the selection
    std::vector<std::uint32_t> sel;
    std::vector<PosMass> pm;  // the candidates' positions and masses, one record each
#pragma omp for schedule(dynamic, kGroupChunk)
    for (std::ptrdiff_t g = 0; g < ng; ++g) {
      const auto grp = groups[static_cast<std::size_t>(g)];
      double HG = 0;  // largest H of the group's targets
      for (std::uint32_t a = grp.begin; a < grp.end; ++a)
        if (!ghost[a]) HG = std::max(HG, S[a].H);
      if (HG == 0) continue;  // ghosts only
      const GroupBox box = group_box(t, grp);
      const bool fast = gather(
          t, cells, per, box, [HG](const WalkCell& k) { return 0.5 * (HG + k.hmax); }, stack, cand);
      const std::size_t nc = cand.n;
      if (fast) {
        // Entry nc is a sentinel far away with no mass and the sentinel state: each target's
        // selection is padded with it to a multiple of kPairPad, so that force_sums runs whole
        // vectors only.
        cand.reserve_more(1);
        bHf.resize(nc + 1);
        for (std::size_t k = 0; k < nc; ++k) bHf[k] = static_cast<float>(S[cand.idx[k]].H);
        cand.x[nc] = cand.y[nc] = cand.z[nc] = kSentinelDistance;
        cand.m[nc] = 0.0;
        cand.idx[nc] = static_cast<std::uint32_t>(n);
        if (pm.size() < nc + 1) pm.resize(2 * (nc + 1));
        pack_positions(cand.x.data(), cand.y.data(), cand.z.data(), cand.m.data(), nc + 1,
                       pm.data());
        bHf[nc] = 0.0f;
        sel.resize(nc + kSelectPad);
      }
      for (std::uint32_t a = grp.begin; a < grp.end; ++a) {
        if (ghost[a]) continue;
        ForceSums fs;
        if (fast) {
          const ForceTarget ta{t.x[a] - box.c[0], t.y[a] - box.c[1], t.z[a] - box.c[2], S[a]};
          // The candidates within reach of this target.
          // A superset of them (single precision); force_sums tests r < (H_a + H_b) / 2 exactly.
          const std::size_t ns =
              select_within(cand.fx.data(), cand.fy.data(), cand.fz.data(), bHf.data(), nc,
                            static_cast<float>(ta.x), static_cast<float>(ta.y),
                            static_cast<float>(ta.z), static_cast<float>(ta.s.H), 0.0f, sel.data());
          const std::size_t np = pad_selection(sel.data(), ns, static_cast<std::uint32_t>(nc));
          const ForceCandidates list{pm.data(), cand.idx.data(), S, np};
          fs = force_sums(prm, ta, list, sel.data());
        } else {
          fs = walk_one(a, stack);
        }
        const std::size_t i = gas[t.index[a]];
        hax[i] = fs.ax;
        hay[i] = fs.ay;
        haz[i] = fs.az;
        dudt[i] = fs.du;
        min_dt = std::min(min_dt, S[a].H / fs.vsig);
        if (h_over_vsig) h_over_vsig[i] = S[a].H / fs.vsig;
      }
    }
  }
  out.min_H_over_vsig = min_dt;
  return out;
}

}  // namespace multizoom::sph
