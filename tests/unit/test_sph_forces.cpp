// SPH force loop (src/sph/forces.hpp): against an independent O(N^2) pair sum of the same
// equations (which checks the neighbour search with H_ij = (H_i + H_j) / 2), exact conservation of
// momentum and energy by the antisymmetric pair terms, and zero force on a uniform lattice.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "multizoom/sph/density.hpp"
#include "multizoom/sph/forces.hpp"
#include "sph_test_common.hpp"

namespace mz = multizoom;
namespace sph = multizoom::sph;

namespace {

using sphtest::gas_cloud;

// The same equations, every pair, written out independently.
void brute_forces(const mz::Particles& p, const mz::Periodicity& per, const sph::ForceParams& f,
                  std::vector<double>& ax, std::vector<double>& ay, std::vector<double>& az,
                  std::vector<double>& du) {
  const std::size_t n = p.size();
  ax.assign(n, 0);
  ay.assign(n, 0);
  az.assign(n, 0);
  du.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d[3] = {per.wrap(p.x[i] - p.x[j], 0), per.wrap(p.y[i] - p.y[j], 1),
                           per.wrap(p.z[i] - p.z[j], 2)};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double H = 0.5 * (p.hsml[i] + p.hsml[j]);
      if (r >= H) continue;
      const double Pi = (f.gamma - 1) * p.rho[i] * p.u[i], Pj = (f.gamma - 1) * p.rho[j] * p.u[j];
      const double ci = std::sqrt(f.gamma * Pi / p.rho[i]), cj = std::sqrt(f.gamma * Pj / p.rho[j]);
      const double v[3] = {p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]};
      const double vr = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
      double visc = 0;
      if (vr < 0) {
        const double h = H / 2, mu = h * vr / (r * r + 0.01 * h * h);
        visc = (-f.alpha * 0.5 * (ci + cj) * mu + f.beta * mu * mu) / (0.5 * (p.rho[i] + p.rho[j]));
      }
      const double X = Pi / (p.rho[i] * p.rho[i]) + Pj / (p.rho[j] * p.rho[j]) + visc;
      const double gW = sph::kernel_dWdr(f.kernel, r, H) / r;  // grad_i W = gW d
      ax[i] -= p.mass[j] * X * gW * d[0];
      ay[i] -= p.mass[j] * X * gW * d[1];
      az[i] -= p.mass[j] * X * gW * d[2];
      if (f.energy == sph::EnergyEquation::Symmetric)
        du[i] += 0.5 * p.mass[j] * X * gW * vr;
      else
        du[i] += p.mass[j] * (Pi / (p.rho[i] * p.rho[i]) + 0.5 * visc) * gW * vr;
    }
}

}  // namespace

TEST(SphForces, MatchBruteForcePairSum) {
  // Same equations summed in another order: agreement to 1e-10 of the largest term scale, for
  // both forms of the energy equation (symmetric isolated, asymmetric periodic). The thin periodic
  // slab makes some groups fall back to per-target tree walks.
  for (const mz::Periodicity per :
       {mz::Periodicity{}, mz::Periodicity{{1, 1, 1}}, mz::Periodicity{{1, 0.15, 0.15}}}) {
    mz::Particles p = gas_cloud(1500, per, 1);
    sph::ForceParams f;
    f.energy = per.box[0] > 0 ? sph::EnergyEquation::Asymmetric : sph::EnergyEquation::Symmetric;
    std::vector<double> ax, ay, az, du, bx, by, bz, bu;
    sph::compute_forces(p, per, f, ax, ay, az, du);
    brute_forces(p, per, f, bx, by, bz, bu);
    double scale = 0, uscale = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      scale = std::max(scale, std::abs(bx[i]) + std::abs(by[i]) + std::abs(bz[i]));
      uscale = std::max(uscale, std::abs(bu[i]));
    }
    ASSERT_GT(scale, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_NEAR(ax[i], bx[i], 1e-10 * scale);
      EXPECT_NEAR(ay[i], by[i], 1e-10 * scale);
      EXPECT_NEAR(az[i], bz[i], 1e-10 * scale);
      EXPECT_NEAR(du[i], bu[i], 1e-10 * uscale);
    }
  }
}

namespace {

void conserve_momentum_and_energy(sph::EnergyEquation eq) {
  const mz::Periodicity per{{1, 1, 1}};
  mz::Particles p = gas_cloud(3000, per, 2);
  std::vector<double> ax, ay, az, du;
  sph::ForceParams f;
  f.energy = eq;
  sph::compute_forces(p, per, f, ax, ay, az, du);
  double px = 0, py = 0, pz = 0, pabs = 0, e = 0, eabs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    px += p.mass[i] * ax[i];
    py += p.mass[i] * ay[i];
    pz += p.mass[i] * az[i];
    pabs += p.mass[i] * std::sqrt(ax[i] * ax[i] + ay[i] * ay[i] + az[i] * az[i]);
    const double work = p.mass[i] * (p.vx[i] * ax[i] + p.vy[i] * ay[i] + p.vz[i] * az[i]);
    e += work + p.mass[i] * du[i];
    eabs += std::abs(work) + std::abs(p.mass[i] * du[i]);
  }
  EXPECT_LT(std::sqrt(px * px + py * py + pz * pz), 1e-12 * pabs);
  EXPECT_LT(std::abs(e), 1e-12 * eabs);
}

}  // namespace

TEST(SphForces, ConserveMomentumAndEnergy) {
  // Antisymmetric pair terms: sum m a = 0 and sum m (v . a + du/dt) = 0 up to rounding (1e-12 of
  // the sums of magnitudes), for both forms of the energy equation.
  for (const auto eq : {sph::EnergyEquation::Symmetric, sph::EnergyEquation::Asymmetric})
    conserve_momentum_and_energy(eq);
}

TEST(SphForces, AsymmetricEnergyEquationDoesNotCoolColdGasByItsHotNeighbours) {
  // A cold particle (u = 1e-8) beside hot expanding gas: with the symmetric form its du/dt is set
  // by the hot pressure and is large and negative (it would pass below u = 0 in one short step);
  // with the asymmetric form du/dt = (P_i / rho_i^2) x (velocity divergence) + viscous heating
  // (>= 0) scales with its own u.
  const mz::Periodicity per{{1, 1, 1}};
  mz::Particles p = gas_cloud(2000, per, 5);
  std::size_t cold = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - 0.5, dy = p.y[i] - 0.5, dz = p.z[i] - 0.5;
    p.vx[i] = dx;  // homologous expansion: every pair recedes, no viscosity
    p.vy[i] = dy;
    p.vz[i] = dz;
    p.u[i] = 100.0;
  }
  // The particle nearest (0.6, 0.5, 0.5) is the cold one.
  double best = 1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d =
        std::pow(p.x[i] - 0.6, 2) + std::pow(p.y[i] - 0.5, 2) + std::pow(p.z[i] - 0.5, 2);
    if (d < best) best = d, cold = i;
  }
  p.u[cold] = 1e-8;
  sph::compute_density(p, per, {});
  std::vector<double> ax, ay, az, du_sym, du_asym;
  sph::ForceParams f;
  EXPECT_EQ(f.energy, sph::EnergyEquation::Asymmetric);  // the default (issue 14)
  f.energy = sph::EnergyEquation::Symmetric;
  sph::compute_forces(p, per, f, ax, ay, az, du_sym);
  f.energy = sph::EnergyEquation::Asymmetric;
  sph::compute_forces(p, per, f, ax, ay, az, du_asym);
  // Symmetric: cools at ~ (P_hot / rho^2) div v ~ 100 x 3: u = 1e-8 is gone in 1e-9 time units.
  EXPECT_LT(du_sym[cold], -1.0);
  // Asymmetric: -(gamma - 1) u div v with div v = 3 (the SPH estimate, within 50%).
  EXPECT_LT(du_asym[cold], 0.0);
  EXPECT_GT(du_asym[cold], -1.5 * (2.0 / 3.0) * 3 * 1e-8);
}

TEST(SphForces, UniformLatticeAtRestFeelsNoForce) {
  // By symmetry every pair on a perfect lattice is balanced by its mirror: forces vanish to
  // rounding (1e-12 of the single-pair scale P / (rho^2 H) summed over neighbours), du/dt = 0.
  mz::Particles p;
  const int n = 12;
  std::uint64_t id = 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        p.push_back(0, id++, 1.0 / (n * n * n), {(i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n},
                    {0, 0, 0});
        p.u.back() = 1.0;
      }
  const mz::Periodicity per{{1, 1, 1}};
  sph::compute_density(p, per, {});
  std::vector<double> ax, ay, az, du;
  sph::compute_forces(p, per, {}, ax, ay, az, du);
  const double scale = 32 * (2.0 / 3.0) / p.hsml[0];  // ~neighbours x P/rho x 1/H (rho = 1)
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(ax[i], 0.0, 1e-12 * scale);
    EXPECT_NEAR(ay[i], 0.0, 1e-12 * scale);
    EXPECT_NEAR(az[i], 0.0, 1e-12 * scale);
    EXPECT_EQ(du[i], 0.0);
  }
}

TEST(SphForces, SameResultForAnyThreadCount) {
  const mz::Periodicity per{{1, 1, 1}};
  mz::Particles p = gas_cloud(2000, per, 3);
  std::vector<double> a1, b1, c1, d1, a2, b2, c2, d2;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  sph::compute_forces(p, per, {}, a1, b1, c1, d1);
  omp_set_num_threads(2);
  sph::compute_forces(p, per, {}, a2, b2, c2, d2);
  omp_set_num_threads(saved);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(d1, d2);
}
