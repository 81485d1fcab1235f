// The comoving SPH force loop (ForceParams::comoving, docs/cosmology.md): (1) on an isolated cloud,
// the comoving results converted with the powers of a are the ordinary (physical) SPH results of
// the same gas written in physical variables, r = a x, v = H r + p / a, rho = rho_c / a^3,
// H_phys = a H_c, u = a^(-3 (gamma - 1)) u~, apart from the pressure term's Hubble-flow share of
// du/dt that the comoving scheme leaves out by construction (computed here by brute force);
// (2) in periodic boxes (including a thin slab whose groups fall back to per-target tree walks)
// the loop matches an independent O(N^2) pair sum of the comoving equations; (3) the default
// factors take the ordinary path.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multizoom/sph/density.hpp"
#include "multizoom/sph/forces.hpp"
#include "sph_test_common.hpp"

namespace mz = multizoom;
namespace sph = multizoom::sph;

namespace {

using sphtest::gas_cloud;

// The comoving equations of forces.hpp, every pair, written out independently.
void brute_comoving(const mz::Particles& p, const mz::Periodicity& per, const sph::ForceParams& f,
                    std::vector<double>& ax, std::vector<double>& du) {
  const std::size_t n = p.size();
  const sph::ComovingFactors& cf = f.comoving;
  ax.assign(3 * n, 0);
  du.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d[3] = {per.wrap(p.x[i] - p.x[j], 0), per.wrap(p.y[i] - p.y[j], 1),
                           per.wrap(p.z[i] - p.z[j], 2)};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = std::sqrt(r2);
      const double H = 0.5 * (p.hsml[i] + p.hsml[j]);
      if (r >= H) continue;
      const double Pi = (f.gamma - 1) * p.rho[i] * p.u[i], Pj = (f.gamma - 1) * p.rho[j] * p.u[j];
      const double ci = std::sqrt(f.gamma * Pi / p.rho[i]), cj = std::sqrt(f.gamma * Pj / p.rho[j]);
      const double v[3] = {p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]};
      const double pr = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];  // p_ij . x_ij
      const double vr = pr + cf.hubble_a2 * r2;                   // with the Hubble flow
      double visc = 0;
      if (vr < 0) {
        const double h = H / 2, mu = cf.fac_mu * h * vr / (r2 + 0.01 * h * h);
        visc = (-f.alpha * 0.5 * (ci + cj) * mu + f.beta * mu * mu) / (0.5 * (p.rho[i] + p.rho[j]));
      }
      const double Ai = Pi / (p.rho[i] * p.rho[i]), Aj = Pj / (p.rho[j] * p.rho[j]);
      const double gW = sph::kernel_dWdr(f.kernel, r, H) / r;
      for (int k = 0; k < 3; ++k) ax[3 * i + k] -= p.mass[j] * (Ai + Aj + visc) * gW * d[k];
      if (f.energy == sph::EnergyEquation::Symmetric)
        du[i] += 0.5 * p.mass[j] * gW * ((Ai + Aj) * pr + visc * vr);
      else
        du[i] += p.mass[j] * gW * (Ai * pr + 0.5 * visc * vr);
    }
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

TEST(SphComoving, FactorsAtScaleFactor) {
  const sph::ComovingFactors f = sph::comoving_factors(0.25, 20.0, 1.4);
  EXPECT_TRUE(f.enabled);
  EXPECT_DOUBLE_EQ(f.hubble_a2, 0.0625 * 20.0);
  EXPECT_NEAR(f.fac_mu, std::pow(0.25, 0.6) / 0.25, 1e-15);
  const sph::ComovingFactors d;  // the default: not comoving
  EXPECT_FALSE(d.enabled);
}

TEST(SphComoving, EqualsPhysicalSphInComovingVariables) {
  // a = 0.25 and H = 20: the Hubble flow a^2 H |x|^2 and p . x are of the same size over a
  // kernel, so the Hubble term decides which pairs feel the viscosity (counted below). Agreement
  // to 1e-10 of the largest term (rounding in sums of ~60 terms, and the powers of a) for
  // gamma 5/3 and 1.4 and both energy equations.
  const double a = 0.25, hub = 20.0;
  for (const double gamma : {5.0 / 3.0, 1.4})
    for (const auto eq : {sph::EnergyEquation::Symmetric, sph::EnergyEquation::Asymmetric}) {
      const mz::Periodicity none;
      const mz::Particles c = gas_cloud(1200, none, 3);
      mz::Particles ph = c;
      const double fu = std::pow(a, -3.0 * (gamma - 1.0));
      for (std::size_t i = 0; i < c.size(); ++i) {
        ph.x[i] = a * c.x[i];
        ph.y[i] = a * c.y[i];
        ph.z[i] = a * c.z[i];
        ph.vx[i] = hub * ph.x[i] + c.vx[i] / a;
        ph.vy[i] = hub * ph.y[i] + c.vy[i] / a;
        ph.vz[i] = hub * ph.z[i] + c.vz[i] / a;
        ph.rho[i] = c.rho[i] / (a * a * a);
        ph.hsml[i] = a * c.hsml[i];
        ph.u[i] = fu * c.u[i];
      }
      sph::ForceParams fp;
      fp.gamma = gamma;
      fp.energy = eq;
      sph::ForceParams fc = fp;
      fc.comoving = sph::comoving_factors(a, hub, gamma);
      std::vector<double> cx, cy, cz, cu, px, py, pz, pu;
      const auto sc = sph::compute_forces(c, none, fc, cx, cy, cz, cu);
      const auto sp = sph::compute_forces(ph, none, fp, px, py, pz, pu);
      // The pressure term's share of the Hubble flow in the physical du/dt, which the comoving
      // scheme omits: 1/2 sum m (A_i + A_j) H r dW/dr (symmetric) or sum m A_i H r dW/dr.
      std::vector<double> hub_du(c.size(), 0.0);
      std::size_t flipped = 0;  // pairs approaching in p but receding physically
      for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t j = 0; j < c.size(); ++j) {
          if (i == j) continue;
          const double d[3] = {ph.x[i] - ph.x[j], ph.y[i] - ph.y[j], ph.z[i] - ph.z[j]};
          const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          const double H = 0.5 * (ph.hsml[i] + ph.hsml[j]);
          if (r >= H) continue;
          const double Ai = (gamma - 1) * ph.u[i] / ph.rho[i],
                       Aj = (gamma - 1) * ph.u[j] / ph.rho[j];
          const double w = ph.mass[j] * hub * r * sph::kernel_dWdr(fp.kernel, r, H);
          hub_du[i] += eq == sph::EnergyEquation::Symmetric ? 0.5 * (Ai + Aj) * w : Ai * w;
          const double pv = (c.vx[i] - c.vx[j]) * (c.x[i] - c.x[j]) +
                            (c.vy[i] - c.vy[j]) * (c.y[i] - c.y[j]) +
                            (c.vz[i] - c.vz[j]) * (c.z[i] - c.z[j]);
          if (pv < 0 && pv + a * a * hub * (r * r / (a * a)) > 0) ++flipped;
        }
      EXPECT_GT(flipped, 1000u) << "the Hubble flow should matter for the viscosity here";
      const double fa = std::pow(a, -3.0 * (gamma - 1.0)) / a;        // physical accel from f_SPH
      const double fe = std::pow(a, -3.0 * (gamma - 1.0)) / (a * a);  // du/dt from (du~/dt)_SPH
      const double s = std::max({max_abs(px), max_abs(py), max_abs(pz)});
      const double su = std::max(max_abs(pu), max_abs(hub_du));
      for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_NEAR(fa * cx[i], px[i], 1e-10 * s);
        EXPECT_NEAR(fa * cy[i], py[i], 1e-10 * s);
        EXPECT_NEAR(fa * cz[i], pz[i], 1e-10 * s);
        EXPECT_NEAR(fe * cu[i], pu[i] - hub_du[i], 1e-10 * su);
      }
      // Physical Courant quantity H_phys / v_sig,phys = a^(1 + 3 (gamma - 1) / 2) H_c / v_sig~.
      EXPECT_NEAR(sp.min_H_over_vsig, std::pow(a, 1.0 + 1.5 * (gamma - 1.0)) * sc.min_H_over_vsig,
                  1e-12 * sp.min_H_over_vsig);
    }
}

TEST(SphComoving, MatchBruteForcePairSum) {
  // The comoving loop against the independent pair sum (1e-10 of the largest term), isolated,
  // periodic and in a thin periodic slab (per-target tree walks), both energy equations.
  for (const mz::Periodicity per :
       {mz::Periodicity{}, mz::Periodicity{{1, 1, 1}}, mz::Periodicity{{1, 0.15, 0.15}}})
    for (const auto eq : {sph::EnergyEquation::Symmetric, sph::EnergyEquation::Asymmetric}) {
      const mz::Particles p = gas_cloud(1500, per, 4);
      sph::ForceParams f;
      f.energy = eq;
      f.comoving = sph::comoving_factors(0.3, 15.0, f.gamma);
      std::vector<double> ax, ay, az, du, b, bu;
      sph::compute_forces(p, per, f, ax, ay, az, du);
      brute_comoving(p, per, f, b, bu);
      const double s = max_abs(b), su = max_abs(bu);
      ASSERT_GT(s, 0);
      for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR(ax[i], b[3 * i], 1e-10 * s);
        EXPECT_NEAR(ay[i], b[3 * i + 1], 1e-10 * s);
        EXPECT_NEAR(az[i], b[3 * i + 2], 1e-10 * s);
        EXPECT_NEAR(du[i], bu[i], 1e-10 * su);
      }
    }
}

TEST(SphComoving, DefaultFactorsGiveTheOrdinaryLoopBitForBit) {
  // enabled = false ignores the other numbers: the ordinary path, identical results.
  const mz::Periodicity per{{1, 1, 1}};
  const mz::Particles p = gas_cloud(1500, per, 5);
  sph::ForceParams f, g;
  g.comoving.hubble_a2 = 7.0;
  g.comoving.fac_mu = 3.0;
  std::vector<double> ax, ay, az, du, bx, by, bz, bu;
  sph::compute_forces(p, per, f, ax, ay, az, du);
  sph::compute_forces(p, per, g, bx, by, bz, bu);
  EXPECT_EQ(ax, bx);
  EXPECT_EQ(ay, by);
  EXPECT_EQ(az, bz);
  EXPECT_EQ(du, bu);
}
