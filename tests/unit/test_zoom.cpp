// The zoom component's building blocks against exact answers: grid interpolation of polynomial
// fields, the splitting of particles (mass, centre of mass, momentum, the virial dispersion, the
// density gradient), the SPH gradients of linear fields, and the boundary files round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include "multizoom/core/error.hpp"
#include "multizoom/io/boundary.hpp"
#include "multizoom/zoom/gradients.hpp"
#include "multizoom/zoom/region.hpp"
#include "multizoom/zoom/split.hpp"

using namespace multizoom;
using namespace multizoom::zoom;

namespace {

// A vector field sampled at the n^3 nodes of r.
std::vector<float> sample(const Region& r, int n, auto f) {
  std::vector<float> a(3 * n * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const auto q = node_position(r, n, i, j, k);
        const auto v = f(q[0], q[1], q[2]);
        const std::size_t m = (static_cast<std::size_t>(i) * n + j) * n + k;
        for (int d = 0; d < 3; ++d) a[3 * m + d] = static_cast<float>(v[d]);
      }
  return a;
}

}  // namespace

TEST(ZoomRegion, ContainsAndDistance) {
  const Region r = Region::centred({0.5, 0.5, 0.5}, 0.5);
  EXPECT_TRUE(r.contains(0.25, 0.5, 0.7499));
  EXPECT_FALSE(r.contains(0.75, 0.5, 0.5));  // half-open upper face
  EXPECT_DOUBLE_EQ(r.distance(0.5, 0.5, 0.5), 0.0);
  EXPECT_NEAR(r.distance(0.85, 0.5, 0.15), std::hypot(0.1, 0.1), 1e-15);
}

TEST(ZoomInterpolation, TrilinearIsExactForLinearFields) {
  const Region r{{0.1, 0.2, 0.3}, 0.4};
  const int n = 5;
  auto f = [](double x, double y, double z) {
    return std::array<double, 3>{1 + 2 * x - y, 3 * z, x + y + z};
  };
  const auto a = sample(r, n, f);
  for (double x : {0.1, 0.17, 0.33, 0.5})
    for (double z : {0.3, 0.41, 0.69}) {
      double out[3] = {0, 0, 0};
      interpolate_add(a.data(), n, r, x, 0.37, z, 1.0, out);
      const auto e = f(x, 0.37, z);
      // Single-precision node values: relative 1e-7 of values of order 1.
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(out[d], e[d], 1e-6);
    }
}

TEST(ZoomInterpolation, CubicIsExactForCubicFieldsAndBeatsTrilinear) {
  const Region r{{0, 0, 0}, 1};
  const int n = 9;
  auto cubic = [](double x, double y, double z) {
    return std::array<double, 3>{x * x * x - y * y, y * z * z, 0.5 * x * y * z};
  };
  const auto a = sample(r, n, cubic);
  for (double x : {0.05, 0.3, 0.52, 0.97}) {
    double out[3] = {0, 0, 0};
    interpolate_cubic_add(a.data(), n, r, x, 0.61, 0.44, 1.0, out);
    const auto e = cubic(x, 0.61, 0.44);
    // Inside, exact for cubics (to single precision); in the outer cells (quadratic through 3
    // nodes) the error is |f'''| / 6 |(x - x0)(x - x1)(x - x2)| <= 0.385 h^3 = 7.5e-4 for x^3.
    const bool face = x < 0.125 || x > 0.875;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(out[d], e[d], face ? 7.6e-4 : 1e-6) << x;
  }
  // A smooth wave: the cubic error falls as h^4, the trilinear as h^2.
  auto wave = [](double x, double, double) {
    return std::array<double, 3>{std::sin(2 * M_PI * x), 0, 0};
  };
  const auto w = sample(r, n, wave);
  double e_lin = 0, e_cub = 0;
  for (double x = 0.2; x < 0.8; x += 0.013) {
    double o1[3] = {0, 0, 0}, o2[3] = {0, 0, 0};
    interpolate_add(w.data(), n, r, x, 0.5, 0.5, 1.0, o1);
    interpolate_cubic_add(w.data(), n, r, x, 0.5, 0.5, 1.0, o2);
    e_lin = std::max(e_lin, std::abs(o1[0] - wave(x, 0, 0)[0]));
    e_cub = std::max(e_cub, std::abs(o2[0] - wave(x, 0, 0)[0]));
  }
  // Trilinear: (k h)^2 / 8 = 0.077; cubic: 3 (k h)^4 / 128 = 0.0089 (bounds of the remainders).
  EXPECT_LT(e_lin, 0.08);
  EXPECT_GT(e_lin, 0.03);
  EXPECT_LT(e_cub, 0.009);
}

TEST(ZoomSplit, RefineOneCopiesAndRejectsNonCubes) {
  Particles p;
  p.push_back(0, 7, 1.0, {0.5, 0.5, 0.5}, {1, 0, 0});
  std::uint64_t next = 100;
  SplitParams prm;
  prm.refine = 1;
  const Particles q = split_particles(p, {}, prm, 0, true, next);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q.id[0], 7u);
  EXPECT_EQ(next, 100u);
  prm.refine = 6;
  EXPECT_THROW(split_particles(p, {}, prm, 0, true, next), InputError);
}

TEST(ZoomSplit, ConservesMassCentreAndMomentumAndVirialises) {
  Particles p;
  p.push_back(0, 3, 0.8, {0.4, 0.5, 0.6}, {0.1, -0.2, 0.3});
  p.rho[0] = 2.0;
  p.u[0] = 0.5;
  p.hsml[0] = 0.3;
  SplitParams prm;
  prm.refine = 8;
  prm.G = 1.0;
  prm.dispersion = 1.0;
  std::uint64_t next = 1000;
  const Particles q = split_particles(p, {}, prm, 5, true, next);
  ASSERT_EQ(q.size(), 8u);
  EXPECT_EQ(next, 1008u);
  double m = 0, cx = 0, px = 0, py = 0, pz = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    m += q.mass[i];
    cx += q.mass[i] * q.x[i];
    px += q.mass[i] * q.vx[i];
    py += q.mass[i] * q.vy[i];
    pz += q.mass[i] * q.vz[i];
    EXPECT_EQ(q.parent_id[i], 3u);
    EXPECT_EQ(q.id[i], 1000u + i);
    EXPECT_DOUBLE_EQ(q.rho[i], 2.0);  // no gradient given
    EXPECT_NEAR(q.hsml[i], 0.15, 1e-15);
  }
  EXPECT_NEAR(m, 0.8, 1e-15);
  EXPECT_NEAR(cx / m, 0.4, 1e-14);  // symmetric sub-lattice without a gradient
  EXPECT_NEAR(px, 0.8 * 0.1, 1e-14);
  EXPECT_NEAR(py, -0.8 * 0.2, 1e-14);
  EXPECT_NEAR(pz, 0.8 * 0.3, 1e-14);
  // Virial: the kinetic energy of the deviations is |W| / 2 of the children.
  double kin = 0, w = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    kin += 0.5 * q.mass[i] *
           (std::pow(q.vx[i] - 0.1, 2) + std::pow(q.vy[i] + 0.2, 2) + std::pow(q.vz[i] - 0.3, 2));
    for (std::size_t j = i + 1; j < 8; ++j)
      w += q.mass[i] * q.mass[j] /
           std::sqrt(std::pow(q.x[i] - q.x[j], 2) + std::pow(q.y[i] - q.y[j], 2) +
                     std::pow(q.z[i] - q.z[j], 2));
  }
  EXPECT_NEAR(kin, 0.5 * w, 1e-12 * w);
  // The children fill the parent's volume m / rho: sub-lattice spacing L / 2.
  double dmin = 1e30;
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = i + 1; j < 8; ++j)
      dmin = std::min(dmin, std::sqrt(std::pow(q.x[i] - q.x[j], 2) + std::pow(q.y[i] - q.y[j], 2) +
                                      std::pow(q.z[i] - q.z[j], 2)));
  EXPECT_NEAR(dmin, 0.5 * std::cbrt(0.8 / 2.0), 1e-12);
}

TEST(ZoomSplit, FollowsTheDensityGradient) {
  // Many parents in a density rising along x: the children's mean x offset is the centroid of
  // the linear profile over the cell, (s / 12) L for density ~ 1 + s x / L.
  Particles p;
  const int n = 400;
  const double rho = 1.0, g = 0.6;  // grad rho along x; L = 1 so s = 0.6
  for (int i = 0; i < n; ++i) {
    p.push_back(0, i + 1, 1.0, {0, 0, 0}, {0, 0, 0});
    p.rho[i] = rho;
    p.u[i] = 1.0;
    p.hsml[i] = 1.0;
  }
  std::vector<double> grad(6 * n, 0.0);
  for (int i = 0; i < n; ++i) {
    grad[6 * i] = g;
    grad[6 * i + 3] = 0.5;  // grad u along x
  }
  SplitParams prm;
  std::uint64_t next = 1;
  const Particles q = split_particles(p, grad, prm, 0, false, next);
  double mx = 0, mu = 0, dr = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    mx += q.x[i] / q.size();
    mu += (q.u[i] - 1.0 - 0.5 * q.x[i]) / q.size();
    dr += (q.rho[i] - rho - g * q.x[i]) / q.size();
  }
  // Along one axis with slope s the children sit at the quantiles +-1/4 of 1 + s x, whose mean
  // is 3 s / 32 + O(s^3) (0.0565 for s = 0.6, exactly computed: (0.29830 - 0.18530) / 2). Rotated
  // axes a see slopes s R_xa and move x by sum_a R_xa 3 s R_xa / 32 = 3 s / 32 for any rotation;
  // the O(s^3) remainder depends on the rotation and stays below 1e-3 here.
  EXPECT_NEAR(mx, 3.0 * 0.6 / 32.0, 1e-3);
  EXPECT_NEAR(mu, 0.0, 1e-12);  // u follows its gradient exactly
  EXPECT_NEAR(dr, 0.0, 1e-12);
}

TEST(ZoomGradients, ExactForLinearFieldsOnALattice) {
  Particles p;
  const int n = 10;
  const double h = 0.1;
  std::uint64_t id = 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double x = (i + 0.5) * h, y = (j + 0.5) * h, z = (k + 0.5) * h;
        p.push_back(0, id++, 1e-3, {x, y, z}, {0, 0, 0});
        p.rho.back() = 2.0 + 0.3 * x - 0.2 * y + 0.1 * z;
        p.u.back() = 1.0 - 0.5 * z;
        p.hsml.back() = 2.5 * h;
      }
  std::vector<std::size_t> all(p.size());
  std::iota(all.begin(), all.end(), 0);
  const std::vector<std::size_t> targets = {555, 123};  // interior particles
  const auto g = sph_gradients(p, targets, all, Periodicity{}, sph::KernelType::CubicSpline);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    EXPECT_NEAR(g[6 * t], 0.3, 1e-10);
    EXPECT_NEAR(g[6 * t + 1], -0.2, 1e-10);
    EXPECT_NEAR(g[6 * t + 2], 0.1, 1e-10);
    EXPECT_NEAR(g[6 * t + 3], 0.0, 1e-10);
    EXPECT_NEAR(g[6 * t + 5], -0.5, 1e-10);
  }
}

TEST(ZoomBoundaryFile, RoundTripsAndRejectsDamage) {
  const auto dir = std::filesystem::temp_directory_path() / "multizoom_test_boundary";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::BoundaryHeader h;
  h.lo = {0.25, 0.25, 0.25};
  h.size = 0.5;
  h.grid = 3;
  h.box = {1, 1, 1};
  h.periodic = true;
  h.mean_density = 1.0;
  h.parent_dt = 0.01;
  h.parent_config = "time: {dt: 0.01}";
  std::vector<io::BoundaryStep> steps(2);
  for (int s = 0; s < 2; ++s) {
    steps[s].step = 10 + s;
    steps[s].time = 0.1 + 0.01 * s;
    steps[s].tidal.resize(3 * 27);
    for (std::size_t k = 0; k < steps[s].tidal.size(); ++k) steps[s].tidal[k] = 0.5f * k + s;
    for (int i = 0; i < s + 1; ++i) {
      steps[s].inflow.push_back(0, 100 + i, 0.01, {0.3, 0.4, 0.5 + 0.01 * i}, {1, 2, 3});
      steps[s].inflow.rho.back() = 1.5;
      steps[s].inflow.ax.back() = -0.25;
    }
    steps[s].inflow_grad.assign(6 * steps[s].inflow.size(), 0.125);
  }
  steps[1].ghosts.push_back(0, 7, 0.02, {0.2, 0.5, 0.5}, {0, 0, 1});
  steps[1].ghost_grad = {1, 2, 3, 4, 5, 6};
  const auto file = dir / io::boundary_file_name(10);
  io::write_boundary_file(file, h, steps);
  ASSERT_EQ(io::list_boundary_files(dir).size(), 1u);
  const auto back = io::read_boundary_steps(file);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].step, 11u);
  EXPECT_DOUBLE_EQ(back[1].time, 0.11);
  EXPECT_EQ(back[1].tidal, steps[1].tidal);
  ASSERT_EQ(back[1].inflow.size(), 2u);
  EXPECT_DOUBLE_EQ(back[1].inflow.z[1], 0.51);
  EXPECT_DOUBLE_EQ(back[1].inflow.ax[1], -0.25);
  EXPECT_DOUBLE_EQ(back[1].inflow.rho[0], 1.5);
  EXPECT_EQ(back[0].ghosts.size(), 0u);
  ASSERT_EQ(back[1].ghosts.size(), 1u);
  EXPECT_EQ(back[1].ghosts.id[0], 7u);
  EXPECT_EQ(back[1].ghost_grad, steps[1].ghost_grad);
  const auto hb = io::read_boundary_header(file);
  EXPECT_EQ(hb.lo, h.lo);
  EXPECT_EQ(hb.grid, 3);
  EXPECT_EQ(hb.parent_config, h.parent_config);
  // A truncated file is refused with InputError (never a crash).
  const auto bad = dir / io::boundary_file_name(99);
  std::filesystem::copy_file(file, bad);
  std::filesystem::resize_file(bad, std::filesystem::file_size(bad) / 2);
  EXPECT_THROW(io::read_boundary_steps(bad), InputError);
  std::filesystem::remove_all(dir);
}
