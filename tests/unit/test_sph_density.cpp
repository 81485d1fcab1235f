// SPH densities and smoothing lengths (src/sph/density.hpp): the neighbour-number condition holds
// to its tolerance, the density equals a brute-force sum at the same H, a uniform lattice gives
// its density, and periodic boxes need not be cubes.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <random>

#include "multizoom/sph/density.hpp"

namespace mz = multizoom;
namespace sph = multizoom::sph;

namespace {

// Simple cubic lattice of nx x ny x nz gas particles filling the box (cell-centred), total mass M.
mz::Particles lattice(int nx, int ny, int nz, std::array<double, 3> L, double M) {
  mz::Particles p;
  const double m = M / (nx * ny * nz);
  std::uint64_t id = 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        p.push_back(0, id++, m,
                    {(i + 0.5) * L[0] / nx, (j + 0.5) * L[1] / ny, (k + 0.5) * L[2] / nz},
                    {0, 0, 0});
  return p;
}

// Kernel-weighted neighbour number by brute force.
double brute_n(const mz::Particles& p, const mz::Periodicity& per, sph::KernelType k, std::size_t i,
               double H) {
  double s = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double dx = per.wrap(p.x[j] - p.x[i], 0), dy = per.wrap(p.y[j] - p.y[i], 1),
                 dz = per.wrap(p.z[j] - p.z[i], 2);
    s += sph::kernel_W(k, std::sqrt(dx * dx + dy * dy + dz * dz), H);
  }
  return 4.0 / 3.0 * std::numbers::pi * H * H * H * s;
}

}  // namespace

TEST(SphDensity, LatticeGivesItsDensityForEveryKernel) {
  // On a uniform lattice every particle is equivalent: H is the same for all, and rho equals the
  // lattice density up to the kernel's discretisation error. Measured on this 16^3 lattice: M4 at
  // 32 neighbours -0.09%; Wendland C2 / C4 at 60 neighbours +1.7% / +1.3% (the Wendland kernels'
  // known positive bias from the self contribution, Dehnen & Aly 2012). Tolerances: 0.5% for M4,
  // 3% for the Wendlands (a few times the measured value, far below a wrong normalisation).
  const mz::Periodicity per{{1, 1, 1}};
  for (auto [k, ngb, tol] : {std::tuple{sph::KernelType::CubicSpline, 32.0, 0.005},
                             std::tuple{sph::KernelType::WendlandC2, 60.0, 0.03},
                             std::tuple{sph::KernelType::WendlandC4, 60.0, 0.03}}) {
    mz::Particles p = lattice(16, 16, 16, {1, 1, 1}, 1.0);
    sph::DensityParams prm;
    prm.kernel = k;
    prm.neighbours = ngb;
    const auto st = sph::compute_density(p, per, prm);
    EXPECT_EQ(st.not_converged, 0u);
    EXPECT_LE(st.max_iterations_used, prm.max_iterations);
    for (std::size_t i = 0; i < p.size(); i += 97) {
      EXPECT_NEAR(p.hsml[i], p.hsml[0], 1e-9 * p.hsml[0]);
      EXPECT_NEAR(p.rho[i], 1.0, tol) << sph::kernel_name(k);
    }
  }
}

TEST(SphDensity, MatchesBruteForceOnClusteredSet) {
  // Independent reference at the H the loop found: the neighbour number to the loop's tolerance
  // and the density to rounding (1e-12).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 0.03);
  mz::Particles p;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    std::array<double, 3> x{};
    for (double& v : x) v = i % 2 ? u(rng) : 0.5 + g(rng);
    p.push_back(0, i + 1, 1.0 + u(rng), x, {0, 0, 0});
  }
  p.push_back(1, 10000, 5.0, {0.5, 0.5, 0.5}, {0, 0, 0});  // dark matter is not a neighbour
  sph::DensityParams prm;
  const auto st = sph::compute_density(p, mz::Periodicity{}, prm);
  EXPECT_EQ(st.not_converged, 0u);
  EXPECT_GT(st.mean_neighbours, 10.0);
  for (std::size_t i = 0; i < 3000; i += 37) {
    const double n = brute_n(p, mz::Periodicity{}, prm.kernel, i, p.hsml[i]);
    EXPECT_NEAR(n / prm.neighbours, 1.0, prm.tolerance * 1.0001);
    const double rho = sph::brute_density(p, mz::Periodicity{}, prm.kernel, i, p.hsml[i]);
    EXPECT_NEAR(p.rho[i], rho, 1e-12 * rho);
  }
  EXPECT_EQ(p.rho[3000], 0.0);  // the dark-matter particle is untouched
}

TEST(SphDensity, NonCubicPeriodicBox) {
  // The Sod-tube box 1 x 1/8 x 1/8 with spacing 1/64: density 1 everywhere (M4 lattice error as
  // above, tolerance 0.5%), including at the short faces where neighbours wrap.
  const std::array<double, 3> L{1.0, 0.125, 0.125};
  mz::Particles p = lattice(64, 8, 8, L, 0.125 * 0.125);
  const mz::Periodicity per{L};
  sph::DensityParams prm;
  prm.neighbours = 32;
  const auto st = sph::compute_density(p, per, prm);
  EXPECT_EQ(st.not_converged, 0u);
  for (std::size_t i = 0; i < p.size(); i += 53) {
    EXPECT_NEAR(p.rho[i], 1.0, 0.005);
    EXPECT_NEAR(p.rho[i], sph::brute_density(p, per, prm.kernel, i, p.hsml[i]), 1e-12);
  }
}

TEST(SphDensity, TinyPeriodicSidesUsePerTargetQueries) {
  // Sides of 4 lattice spacings: one periodic image per tree leaf cannot serve a whole group, so
  // the loop falls back to per-target queries (counted), and must still match the brute-force sum
  // over minimum images; a roomy box uses the group lists only.
  const std::array<double, 3> L{1.0, 4.0 / 64, 4.0 / 64};
  mz::Particles p = lattice(64, 4, 4, L, L[1] * L[2]);
  const mz::Periodicity per{L};
  sph::DensityParams prm;
  prm.neighbours = 16;
  const auto st = sph::compute_density(p, per, prm);
  EXPECT_EQ(st.not_converged, 0u);
  EXPECT_GT(st.per_target_queries, 0u);
  for (std::size_t i = 0; i < p.size(); i += 37)
    EXPECT_NEAR(p.rho[i], sph::brute_density(p, per, prm.kernel, i, p.hsml[i]), 1e-12);
  mz::Particles q = lattice(16, 16, 16, {1, 1, 1}, 1.0);
  sph::compute_density(q, mz::Periodicity{{1, 1, 1}}, prm);  // cold start
  EXPECT_EQ(sph::compute_density(q, mz::Periodicity{{1, 1, 1}}, prm).per_target_queries, 0u);
}

TEST(SphDensity, SameResultForAnyThreadCount) {
  mz::Particles a = lattice(10, 10, 10, {1, 1, 1}, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (std::size_t i = 0; i < a.size(); ++i) a.x[i] = std::fmod(a.x[i] + u(rng) + 1.0, 1.0);
  mz::Particles b = a;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  sph::compute_density(a, mz::Periodicity{{1, 1, 1}}, {});
  omp_set_num_threads(2);
  sph::compute_density(b, mz::Periodicity{{1, 1, 1}}, {});
  omp_set_num_threads(saved);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.hsml, b.hsml);
}

TEST(SphDensity, AlwaysTerminates) {
  // Asking for more neighbours than the box holds within half its side cannot converge: the loop
  // stops at max_iterations and reports it.
  mz::Particles p = lattice(4, 4, 4, {1, 1, 1}, 1.0);
  sph::DensityParams prm;
  prm.neighbours = 500;
  prm.max_iterations = 20;
  const auto st = sph::compute_density(p, mz::Periodicity{{1, 1, 1}}, prm);
  EXPECT_EQ(st.not_converged, p.size());
  EXPECT_LE(st.max_iterations_used, 21);
}

TEST(SphDensity, SmoothingLengthsThatGrowPastTheirOwnListsMatchBruteForce) {
  // Each target first iterates on its pair list within 1.02 times its starting H. Starting from
  // converged H scaled by 0.85-1.05 (so many must grow past their own lists, some past the group's
  // radius too), the loop must still meet the neighbour-number tolerance and give the brute-force
  // density at the H it found (to rounding, 1e-12), and report the redone lists.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  mz::Particles p = lattice(12, 12, 12, {1, 1, 1}, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) p.y[i] = std::fmod(p.y[i] + 0.03 * u(rng), 1.0);
  const mz::Periodicity per{{1, 1, 1}};
  sph::DensityParams prm;
  prm.neighbours = 40;
  sph::compute_density(p, per, prm);
  for (double& h : p.hsml) h *= 0.85 + 0.2 * u(rng);
  const auto st = sph::compute_density(p, per, prm);
  EXPECT_EQ(st.not_converged, 0u);
  EXPECT_GT(st.widened_lists, p.size() / 4);
  for (std::size_t i = 0; i < p.size(); i += 23) {
    const double n = brute_n(p, per, prm.kernel, i, p.hsml[i]);
    EXPECT_NEAR(n / prm.neighbours, 1.0, prm.tolerance * 1.0001);
    const double rho = sph::brute_density(p, per, prm.kernel, i, p.hsml[i]);
    EXPECT_NEAR(p.rho[i], rho, 1e-12 * rho);
  }
}
