#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cell_list.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/sticky/module.hpp"

namespace multizoom::sticky {

namespace {

constexpr std::uint8_t kGas = static_cast<std::uint8_t>(Species::Gas);

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

struct Candidate {
  double tau;               // contact time, fraction of the step
  std::uint64_t lo, hi;     // the pair's IDs, lo < hi (the tie break)
  std::size_t i, j;         // indices into the particles
  std::array<double, 3> n;  // unit vector from i to j at contact
};

bool before(const Candidate& a, const Candidate& b) {
  if (a.tau != b.tau) return a.tau < b.tau;
  if (a.lo != b.lo) return a.lo < b.lo;
  return a.hi < b.hi;
}

// The members' positions and the velocities of their straight-line motion over the step,
// indexed by member.
struct Motion {
  std::vector<double> x, y, z, vx, vy, vz;
};

// The pair of members (k, l) (particles i, j) as a candidate, if it meets the swept test.
bool test_pair(const Particles& p, const Motion& mo, std::size_t k, std::size_t l, std::size_t i,
               std::size_t j, const Periodicity& per, double drift, double radius, Candidate& c) {
  const std::array<double, 3> r = {per.wrap(mo.x[l] - mo.x[k], 0), per.wrap(mo.y[l] - mo.y[k], 1),
                                   per.wrap(mo.z[l] - mo.z[k], 2)};
  const std::array<double, 3> d = {(mo.vx[l] - mo.vx[k]) * drift, (mo.vy[l] - mo.vy[k]) * drift,
                                   (mo.vz[l] - mo.vz[k]) * drift};
  const double tau = contact(r, d, radius, c.n);
  if (tau < 0) return false;
  c.tau = tau;
  c.i = i;
  c.j = j;
  c.lo = std::min(p.id[i], p.id[j]);
  c.hi = std::max(p.id[i], p.id[j]);
  return true;
}

}  // namespace

double collide(std::array<double, 3>& vi, std::array<double, 3>& vj, double mi, double mj,
               const std::array<double, 3>& n, double beta_r, double beta_t) {
  const std::array<double, 3> v = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
  const double vr = dot(v, n);
  const std::array<double, 3> vt = {v[0] - vr * n[0], v[1] - vr * n[1], v[2] - vr * n[2]};
  const double M = mi + mj;
  const double mu = mi * mj / M;
  // The change of the relative velocity: -(1 + beta_r) v_r n - (1 - beta_t) v_t; each particle
  // takes its mass share with opposite signs (total momentum unchanged to round-off).
  for (int a = 0; a < 3; ++a) {
    const double dv = -(1.0 + beta_r) * vr * n[a] - (1.0 - beta_t) * vt[a];
    vi[a] -= (mj / M) * dv;
    vj[a] += (mi / M) * dv;
  }
  return 0.5 * mu * ((1.0 - beta_r * beta_r) * vr * vr + (1.0 - beta_t * beta_t) * dot(vt, vt));
}

// With r0 = r - d the separation at the step's start, the separation at fraction tau is
// r0 + d tau. Contact: the smallest tau in [0, 1] with |r0 + d tau| <= R and (r0 + d tau) . d < 0
// (approaching). At tau = 0 when the pair starts inside R and approaching; else the entry root of
// |r0 + d tau|^2 = R^2.
double contact(const std::array<double, 3>& r, const std::array<double, 3>& d, double radius,
               std::array<double, 3>& n) {
  const std::array<double, 3> r0 = {r[0] - d[0], r[1] - d[1], r[2] - d[2]};
  const double b = dot(r0, d);
  if (!(b < 0)) return -1.0;  // receding (or at rest) over the whole step
  const double dd = dot(d, d);
  const double c = dot(r0, r0) - radius * radius;
  double tau;
  if (c <= 0) {
    tau = 0.0;
  } else {
    const double disc = b * b - dd * c;
    if (disc < 0) return -1.0;         // passes by outside R
    tau = c / (-b + std::sqrt(disc));  // the smaller root (-b - sqrt(disc)) / dd, stably
    if (tau > 1.0) return -1.0;        // reaches R only after the step
  }
  const std::array<double, 3> s = {r0[0] + d[0] * tau, r0[1] + d[1] * tau, r0[2] + d[2] * tau};
  const double len = std::sqrt(dot(s, s));
  if (!(len > 0)) return -1.0;  // coincident: no direction
  n = {s[0] / len, s[1] / len, s[2] / len};
  return tau;
}

StepStats collide_step(Particles& p, std::span<const std::size_t> members, const Periodicity& per,
                       double drift, const Params& prm, double radius, Search search,
                       const std::array<const double*, 3>& motion) {
  StepStats st;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(members.size());
  if (n < 2) return st;
  // Each member's displacement over the step; a pair that touches within the step is within
  // R + |d_i| + |d_j| at its end, so the member with the larger displacement (the lower index on
  // a tie) finds it within R + 2 |d|: it owns the pair, and no pair is found twice.
  const std::size_t nm = members.size();
  Motion mo;
  for (auto* v : {&mo.x, &mo.y, &mo.z, &mo.vx, &mo.vy, &mo.vz}) v->resize(nm);
  std::vector<double> disp(nm);
  for (std::size_t k = 0; k < nm; ++k) {
    const std::size_t i = members[k];
    mo.x[k] = p.x[i];
    mo.y[k] = p.y[i];
    mo.z[k] = p.z[i];
    mo.vx[k] = motion[0] ? motion[0][k] : p.vx[i];
    mo.vy[k] = motion[1] ? motion[1][k] : p.vy[i];
    mo.vz[k] = motion[2] ? motion[2][k] : p.vz[i];
    disp[k] = std::abs(drift) *
              std::sqrt(mo.vx[k] * mo.vx[k] + mo.vy[k] * mo.vy[k] + mo.vz[k] * mo.vz[k]);
  }
  const std::vector<double>&x = mo.x, &y = mo.y, &z = mo.z;
  auto owns = [&](std::size_t k, std::size_t l) {
    return disp[k] > disp[l] || (disp[k] == disp[l] && k < l);
  };
  const int nt = n > 256 ? omp_get_max_threads() : 1;
  std::vector<std::vector<Candidate>> found(static_cast<std::size_t>(nt));
  if (search == Search::AllPairs) {
#pragma omp parallel num_threads(nt)
    {
      std::vector<Candidate>& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
      Candidate c{};
#pragma omp for schedule(static)
      for (std::ptrdiff_t k = 0; k < n; ++k)
        for (std::ptrdiff_t l = k + 1; l < n; ++l)
          if (test_pair(p, mo, static_cast<std::size_t>(k), static_cast<std::size_t>(l),
                        members[static_cast<std::size_t>(k)], members[static_cast<std::size_t>(l)],
                        per, drift, radius, c))
            mine.push_back(c);
    }
  } else {
    // Cells as wide as the search radius R + 2 |d| of the 97th-percentile member: pairs of the
    // members within it (`slow`) lie in the same or adjacent cells (|r| < R + |d_i| + |d_j| <=
    // the width) and come from the half-shell pair loop; every faster member queries its own
    // radius R + 2 |d| and takes its pairs with slow members, and with fast ones it owns.
    std::vector<double> sorted = disp;
    const std::size_t q = static_cast<std::size_t>(0.97 * static_cast<double>(n - 1));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(q), sorted.end());
    const double width = radius + 2.0 * sorted[q];
    CellList cells;
    cells.build(x.data(), y.data(), z.data(), disp.size(), per, width, disp.data());
    const bool pairs = cells.pairs_apply();
    // Slow: R + 2 |d| <= width, i.e. |d| <= dmax (the pair loop's members).
    const double dmax = pairs ? 0.5 * (width - radius) : -1.0;
    std::vector<std::uint8_t> fast(disp.size());
    for (std::size_t k = 0; k < disp.size(); ++k) fast[k] = disp[k] > dmax ? 1 : 0;
    const std::ptrdiff_t nc = static_cast<std::ptrdiff_t>(cells.cells());
#pragma omp parallel num_threads(nt)
    {
      std::vector<Candidate>& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
      Candidate c{};
      if (pairs) {
#pragma omp for schedule(static, 64)
        for (std::ptrdiff_t cc = 0; cc < nc; ++cc)
          cells.for_each_adjacent_pair(
              static_cast<std::size_t>(cc), static_cast<std::size_t>(cc) + 1, radius, dmax,
              [&](std::size_t k, std::size_t l, double /*r2*/) {
                const std::size_t a = std::min(k, l), b = std::max(k, l);
                if (test_pair(p, mo, a, b, members[a], members[b], per, drift, radius, c))
                  mine.push_back(c);
              });
      }
#pragma omp for schedule(static)
      for (std::ptrdiff_t k = 0; k < n; ++k) {
        const std::size_t ks = static_cast<std::size_t>(k);
        if (!fast[ks]) continue;
        cells.for_each_within(
            x[ks], y[ks], z[ks], radius + 2.0 * disp[ks], [&](std::size_t l, double r2) {
              if (l == ks || (fast[l] && !owns(ks, l))) return;
              const double reach = radius + disp[ks] + disp[l];
              if (r2 >= reach * reach) return;
              const std::size_t a = std::min(ks, l), b = std::max(ks, l);
              if (test_pair(p, mo, a, b, members[a], members[b], per, drift, radius, c))
                mine.push_back(c);
            });
      }
    }
  }
  std::vector<Candidate> all;
  for (auto& f : found) all.insert(all.end(), f.begin(), f.end());
  std::sort(all.begin(), all.end(), before);
  st.pairs = all.size();
  // Earliest contacts first; a particle collides at most once.
  std::vector<std::uint8_t> busy(p.size(), 0);
  for (const Candidate& c : all) {
    if (busy[c.i] || busy[c.j]) continue;
    std::array<double, 3> vi = {p.vx[c.i], p.vy[c.i], p.vz[c.i]};
    std::array<double, 3> vj = {p.vx[c.j], p.vy[c.j], p.vz[c.j]};
    // The response acts on the velocities now (after the step's second kick): a pair the kick
    // has already turned apart does not collide.
    if (!(dot({vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]}, c.n) < 0)) continue;
    busy[c.i] = busy[c.j] = 1;
    st.dissipated += collide(vi, vj, p.mass[c.i], p.mass[c.j], c.n, prm.beta_r, prm.beta_t);
    p.vx[c.i] = vi[0];
    p.vy[c.i] = vi[1];
    p.vz[c.i] = vi[2];
    p.vx[c.j] = vj[0];
    p.vy[c.j] = vj[1];
    p.vz[c.j] = vj[2];
    ++st.collided;
  }
  return st;
}

namespace {

class Sticky final : public module::Module {
 public:
  Sticky(const module::Frame& frame, const Params& prm) : frame_(frame), prm_(prm) {
    if (frame.periodic) per_.box = frame.box;
  }
  std::string name() const override { return "sticky"; }
  // The cold particles' velocities after the first kick: those the drift moved them with.
  void after_drift(module::World& w, const module::Interval& /*iv*/) override {
    const Particles& p = w.particles();
    drifted_.clear();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == kGas && p.phase[i] != 0) drifted_.push_back(i);
    for (auto* v : {&hvx_, &hvy_, &hvz_}) v->resize(drifted_.size());
    for (std::size_t k = 0; k < drifted_.size(); ++k) {
      hvx_[k] = p.vx[drifted_[k]];
      hvy_[k] = p.vy[drifted_[k]];
      hvz_[k] = p.vz[drifted_[k]];
    }
  }
  void resume(module::World& /*w*/, const module::State& s) override {
    dissipated_ = s.get_double("dissipated", 0.0);
    collisions_ = s.get_u64("collisions", 0);
  }
  // Collisions over the step just completed, with the velocities after its second kick and the
  // positions at its end; the radius is physical (comoving: radius / a at the step's end).
  void sources(module::World& w, const module::Interval& iv) override {
    Particles& p = w.particles();
    const auto select = [](const Particles& q) {
      std::vector<std::size_t> c;
      for (std::size_t i = 0; i < q.size(); ++i)
        if (q.type[i] == kGas && q.phase[i] != 0) c.push_back(i);
      return c;
    };
    cold_ = select(p);
    const double radius = frame_.comoving() ? prm_.radius / iv.a1 : prm_.radius;
    // The drift's velocities where the cold set is the one of the drift (a particle that turned
    // cold at the last step's end is cold since; a set changed in between falls back to the
    // velocities now).
    const bool same = drifted_ == cold_;
    const std::array<const double*, 3> motion = {
        same ? hvx_.data() : nullptr, same ? hvy_.data() : nullptr, same ? hvz_.data() : nullptr};
    const StepStats st =
        collide_step(p, cold_, per_, iv.drift, prm_, radius, Search::CellList, motion);
    dissipated_ += st.dissipated;
    collisions_ += st.collided;
  }
  double energy_added(const Particles& /*p*/) const override { return -dissipated_; }
  std::vector<std::string> columns() const override { return {"E_sticky", "N_collisions"}; }
  void column_values(const Particles& /*p*/, std::vector<double>& out) const override {
    out.push_back(dissipated_);
    out.push_back(static_cast<double>(collisions_));
  }
  void parameters(module::Parameters& out) const override {
    out.numbers.emplace_back("StickyRadius", prm_.radius);
    out.numbers.emplace_back("StickyBetaR", prm_.beta_r);
    out.numbers.emplace_back("StickyBetaT", prm_.beta_t);
  }
  void save(module::State& s) override {
    s.set("dissipated", dissipated_);
    s.set("collisions", collisions_);
  }

 private:
  const module::Frame& frame_;
  Params prm_;
  Periodicity per_;
  std::vector<std::size_t> cold_, drifted_;
  std::vector<double> hvx_, hvy_, hvz_;  // velocities of drifted_ after the first kick
  double dissipated_ = 0.0;
  std::uint64_t collisions_ = 0;
};

}  // namespace

config::Schema schema() {
  using config::Kind;
  config::Schema s;
  s.add({"sticky",
         {config::key("enabled", Kind::Bool, "false",
                      "inelastic collisions of the cold gas particles (sticky particles)"),
          config::key("radius", Kind::Double, "0.1",
                      "collision radius (internal length units; physical in comoving runs)", 0.0,
                      std::numeric_limits<double>::infinity(), true),
          config::key("beta_r", Kind::Double, "0.7",
                      "restitution of the radial relative velocity (0: fully inelastic)", 0.0, 1.0),
          config::key("beta_t", Kind::Double, "0.7",
                      "restitution of the tangential relative velocity (1: no friction)", 0.0,
                      1.0)}});
  return s;
}

Params parse(const YAML::Node& s) {
  Params p;
  if (!s) return p;
  p.enabled = s["enabled"].as<bool>();
  p.radius = s["radius"].as<double>();
  p.beta_r = s["beta_r"].as<double>();
  p.beta_t = s["beta_t"].as<double>();
  return p;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& /*p*/) {
  const Params prm = parse(used["sticky"]);
  if (!prm.enabled) return nullptr;
  frame.require_physical_units("sticky");
  return std::make_unique<Sticky>(frame, prm);
}

}  // namespace multizoom::sticky
