// The near sources' gravity across a face (zoom/replay.cpp). A uniform medium: a child lattice
// (spacing a, mass m) inside the region and a parent lattice (2a, 8m) outside it. Plummer
// softening is the Newtonian field of Plummer-smoothed masses (1D marginal e^2 / 2 (z^2 +
// e^2)^1.5), so softening the outside with eps_p > eps_c leaks less of the outside's mass across
// the face than the child's own softening would, and a continuum is pulled inward by 2 pi G rho
// (eps_p - eps_c) at the face. The child's field (its own lattice directly plus
// Replay::add_external of the recorded sources) minus that of the child lattice filling
// everything isolates the effect.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "multizoom/gravity/direct.hpp"
#include "multizoom/io/boundary.hpp"
#include "multizoom/zoom/replay.hpp"

using namespace multizoom;

namespace {

// Inward field at depth d inside the face of the outside as lattice planes, each a Plummer-
// smoothed sheet (field 2 pi G Sigma s / sqrt(s^2 + e^2) at distance s, in-plane granularity
// neglected: it falls as exp(-2 pi s / spacing)): the parent's planes (spacing 2a, Sigma 2 m / a^2,
// softening e_out) minus the child's (spacing a, Sigma m / a^2, eps_c) that they replace.
double sheet_pull(double d, double a, double m, double e_out, double eps_c, double depth) {
  double g = 0;
  for (double x = a / 2; x < depth; x += a) g += m / (a * a) * (d + x) / std::hypot(d + x, eps_c);
  for (double x = a; x < depth; x += 2 * a)
    g -= 2 * m / (a * a) * (d + x) / std::hypot(d + x, e_out);
  return 2 * std::numbers::pi * g;
}

struct Pull {
  double mean = 0;      // mean inward acceleration difference of the layer's targets
  double analytic = 0;  // the planar prediction averaged over the same targets
};

// The layer of child particles within depth D of the face x = lo, near its centre.
Pull face_pull(const std::string& softening, bool split) {
  const double a = 1.0 / 32, eps_c = 0.01, eps_p = 0.02, lo = 0.25, size = 0.5;
  const double m = a * a * a;  // rho = 1
  auto inside = [&](double x, double y, double z) {
    return x >= lo && x < lo + size && y >= lo && y < lo + size && z >= lo && z < lo + size;
  };
  Particles child, full, parent;
  std::uint64_t id = 1;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j)
      for (int k = 0; k < 32; ++k) {
        const std::array<double, 3> q{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a};
        full.push_back(1, id, m, q, {0, 0, 0});
        if (inside(q[0], q[1], q[2])) child.push_back(1, id, m, q, {0, 0, 0});
        ++id;
      }
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 16; ++k) {
        const std::array<double, 3> q{(i + 0.5) * 2 * a, (j + 0.5) * 2 * a, (k + 0.5) * 2 * a};
        if (!inside(q[0], q[1], q[2])) parent.push_back(1, id++, 8 * m, q, {0, 0, 0});
      }
  // A recording of one step: no tidal field, every parent particle outside as a near source.
  const auto dir = std::filesystem::temp_directory_path() / "multizoom_test_zoom_sources";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::BoundaryHeader h;
  h.lo = {lo, lo, lo};
  h.size = size;
  h.grid = 2;
  h.mean_density = 1.0;
  h.parent_dt = 0.01;
  h.parent_softening = eps_p;
  h.source_shell = 1.0;
  std::vector<io::BoundaryStep> steps(2);
  for (int s = 0; s < 2; ++s) {
    steps[s].step = s;
    steps[s].time = 0.01 * s;
    steps[s].tidal.assign(3 * 8, 0.0f);
    steps[s].sources = parent;
  }
  io::write_boundary_file(dir / io::boundary_file_name(0), h, steps);
  zoom::ReplayParams rp;
  rp.enabled = true;
  rp.dir = dir;
  rp.refine = 8;
  rp.source_child_softening = softening == "child";
  rp.split_sources = split;
  gravity::Params gp;
  gp.method = "direct";
  gp.softening = eps_c;
  zoom::Replay replay(rp, gp);
  // Targets: child particles within 3 eps_p of the face x = lo, |y - 1/2|, |z - 1/2| < 0.1.
  std::vector<double> tx, ty, tz;
  for (std::size_t i = 0; i < child.size(); ++i)
    if (child.x[i] - lo < 3 * eps_p && std::abs(child.y[i] - 0.5) < 0.1 &&
        std::abs(child.z[i] - 0.5) < 0.1) {
      tx.push_back(child.x[i]);
      ty.push_back(child.y[i]);
      tz.push_back(child.z[i]);
    }
  const std::size_t n = tx.size();
  auto field = [&](const Particles& src, std::vector<double>& ax) {
    std::vector<double> ay(n), az(n), pot(n);
    ax.assign(n, 0.0);
    auto solver = gravity::make_solver(gp);
    gravity::Sources s{src.x.data(), src.y.data(), src.z.data(), src.mass.data(), src.size()};
    gravity::Targets t{tx.data(), ty.data(),  tz.data(), ax.data(), ay.data(),
                       az.data(), pot.data(), n,         false,     false};
    solver->compute(s, t);
  };
  std::vector<double> ref, own;
  field(full, ref);
  field(child, own);
  std::vector<double> ay(n, 0.0), az(n, 0.0);
  replay.add_external(0.0, tx.data(), ty.data(), tz.data(), n, own.data(), ay.data(), az.data());
  Pull p;
  const double e_out = softening == "child" ? eps_c : eps_p;
  for (std::size_t i = 0; i < n; ++i) {
    p.mean += (own[i] - ref[i]) / n;  // +x is inward at the face x = lo
    p.analytic += sheet_pull(tx[i] - lo, a, m, e_out, eps_c, lo) / n;
  }
  std::filesystem::remove_all(dir);
  return p;
}

}  // namespace

// Unsplit sources: the measured pull matches the sheet sum (0.019 with the parent's softening;
// tolerance 10% + 1e-3 for the in-plane granularity and the finite face). Split sources (the
// default): the parent's softening still pulls (planar estimate for a continuum: 2 pi G rho
// (eps_p - eps_c) at the face), the child's leaves under a tenth of it (the lattices'
// discreteness; measured 0.001 against 0.025).
TEST(ZoomSources, ParentSofteningPullsAcrossTheFaceChildSofteningDoesNot) {
  const Pull parent = face_pull("parent", false), child = face_pull("child", false);
  EXPECT_GT(parent.mean, 0.01);
  EXPECT_NEAR(parent.mean, parent.analytic, 0.1 * parent.analytic + 1e-3);
  EXPECT_NEAR(child.mean, child.analytic, 0.1 * std::abs(child.analytic) + 1e-3);
  const Pull parent_split = face_pull("parent", true), child_split = face_pull("child", true);
  EXPECT_GT(parent_split.mean, 0.01);
  EXPECT_LT(std::abs(child_split.mean), 0.1 * parent_split.mean);
  std::printf(
      "face pull, unsplit: parent softening %.5f (sheets %.5f), child %.5f (sheets %.5f); "
      "split: parent %.5f, child %.5f\n",
      parent.mean, parent.analytic, child.mean, child.analytic, parent_split.mean,
      child_split.mean);
}
