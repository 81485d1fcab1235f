#include "multizoom/ics/cosmo_ics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "multizoom/core/error.hpp"
#include "multizoom/core/memory.hpp"
#include "multizoom/cosmology/growth.hpp"
#include "multizoom/ics/spectrum.hpp"
#include "multizoom/ics/zeldovich.hpp"

namespace multizoom::ics {

using config::key;
using config::Kind;

config::Section cosmo_ics_schema() {
  return {
      "cosmo_ics",
      {key("n", Kind::Int, "32", "particles per side per species (grid; even)", 2.0, 2048.0),
       key("box", Kind::Double, "20.0", "comoving box side (internal units: Mpc/h)", 0.0, INFINITY,
           true),
       key("spectral_index", Kind::Double, "-2.0",
           "power-law P ~ k^n when no table is given (paper: -2)", -3.0, 1.0, true),
       key("table", Kind::String, std::nullopt,
           "power spectrum table: two columns k (h/Mpc) and P(k) (any normalisation)"),
       key("sigma_8", Kind::Double, "0.8", "linear r.m.s. in top-hat spheres of r_8 at z = 0", 0.0,
           INFINITY, true),
       key("r_8", Kind::Double, "8.0", "radius of the sigma_8 sphere (Mpc/h)", 0.0, INFINITY, true),
       key("seed", Kind::Int, "1", "random seed of the white noise", 0.0),
       key("gas", Kind::Bool, "true", "a gas particle per dark-matter particle (paper)"),
       key("temperature", Kind::Double, "1000.0", "gas temperature at z_begin (K)", 0.0),
       key("mu", Kind::Double, "1.22", "mean molecular weight of the gas", 0.0, INFINITY, true),
       key("gamma", Kind::Double, "1.6666666666666667", "adiabatic index of the gas", 1.0, 10.0,
           true),
       key("parent", Kind::String, std::nullopt,
           "IC file of the previous zoom level (its /Displacement/Grid): make the next level"),
       key("center", Kind::Triple, std::nullopt,
           "centre [x, y, z] of this level's sub-box (top-level frame; with parent)"),
       key("glass", Kind::String, std::nullopt,
           "glass file (e.g. from `multizoom ic glass`) tiled over the box as the unperturbed "
           "particles instead of the grid (level 1 only)"),
       key("lpt", Kind::Int, "1",
           "Lagrangian perturbation order: 1 Zel'dovich (paper), 2 second order (level 1 only)",
           1.0, 2.0),
       key("glass_tiles", Kind::Int, "1", "glass tiles per side of the box", 1.0, 64.0),
       key("store_displacement", Kind::Bool, "true",
           "write /Displacement/Grid, the displacement a next zoom level reads")}};
}

CosmoIcParams parse_cosmo_ics(const YAML::Node& s, const std::string& origin,
                              const std::string& base_dir) {
  CosmoIcParams p;
  p.origin = origin;
  p.n = s["n"].as<int>();
  if (p.n % 2 != 0)
    throw InputError(fmt::format("{}: cosmo_ics.n: must be even, got {}", origin, p.n));
  // Dark matter and gas, and the displacement grids and transforms beside them.
  check_memory(2.0 * p.n * p.n * p.n, 4 * kParticleBytes, "cosmo_ics.n", origin);
  p.box = s["box"].as<double>();
  p.spectral_index = s["spectral_index"].as<double>();
  if (s["table"]) {
    std::filesystem::path t(s["table"].as<std::string>());
    if (t.is_relative()) t = std::filesystem::path(base_dir) / t;
    p.table = t.string();
  }
  p.sigma_8 = s["sigma_8"].as<double>();
  p.r_8 = s["r_8"].as<double>();
  p.seed = s["seed"].as<std::uint64_t>();
  p.gas = s["gas"].as<bool>();
  p.temperature = s["temperature"].as<double>();
  p.mu = s["mu"].as<double>();
  p.gamma = s["gamma"].as<double>();
  p.store_displacement = s["store_displacement"].as<bool>();
  p.glass_tiles = s["glass_tiles"].as<int>();
  p.lpt = s["lpt"].as<int>();
  if (p.lpt == 2 && s["parent"])
    throw InputError(fmt::format(
        "{}: cosmo_ics.lpt: 2 is for level 1 only (deeper levels are first order)", origin));
  if (s["glass"]) {
    std::filesystem::path t(s["glass"].as<std::string>());
    if (t.is_relative()) t = std::filesystem::path(base_dir) / t;
    p.glass = t.string();
    if (s["parent"])
      throw InputError(fmt::format(
          "{}: cosmo_ics.glass: glass bases are for level 1 only (no cosmo_ics.parent)", origin));
  }
  if (s["parent"]) {
    std::filesystem::path t(s["parent"].as<std::string>());
    if (t.is_relative()) t = std::filesystem::path(base_dir) / t;
    p.parent = t.string();
    if (!s["center"])
      throw InputError(
          fmt::format("{}: cosmo_ics.center: required with cosmo_ics.parent (the "
                      "centre of the sub-box of the new level)",
                      origin));
    const YAML::Node cn = s["center"];
    for (int a = 0; a < 3; ++a)
      p.center[a] = cn.IsSequence() ? cn[a].as<double>() : cn.as<double>();
  } else if (s["center"]) {
    throw InputError(fmt::format(
        "{}: cosmo_ics.center: only with cosmo_ics.parent (level 1 is the whole box)", origin));
  }
  return p;
}

Units gadget_cosmological_units(double h) {
  constexpr double kMsunG = 1.98841e33;  // IAU 2015 nominal solar mass
  return Units::from_cgs(cosmology::kMpcCm / h, 1e10 * kMsunG / h, 1e5);
}

namespace {

// The particles on a tiled glass: tile (a, b, c) of side L / tiles holds the glass points at
// ((a, b, c) + u) L / tiles (dark matter, IDs tile by tile in the glass's order) and, with gas,
// the same points shifted by half the mean spacing along every axis; psi by tricubic
// interpolation of the level-1 storage grid.
Particles glass_particles(const CosmoIcParams& p, const DisplacementGrid& g,
                          const DisplacementGrid* g2, double D, double D2, double f2_over_f,
                          double vfac, double omega_m, double omega_b, double rho_crit,
                          double u_gas) {
  const std::size_t per_tile = p.glass_points.size();
  const std::size_t tiles = static_cast<std::size_t>(p.glass_tiles);
  const std::size_t count = per_tile * tiles * tiles * tiles;
  const double side = p.box / p.glass_tiles, V = p.box * p.box * p.box;
  const double half = 0.5 * p.box / std::cbrt(static_cast<double>(count));
  const double m_dm = (p.gas ? omega_m - omega_b : omega_m) * rho_crit * V / count;
  const double m_gas = omega_b * rho_crit * V / count;
  auto wrap = [L = p.box](double v) {
    v -= L * std::floor(v / L);
    return v >= L ? v - L : v;
  };
  Particles out;
  out.resize(count * (p.gas ? 2 : 1));
  for (int species = 0; species < (p.gas ? 2 : 1); ++species) {
    const double shift = species == 0 ? 0.0 : half;
#pragma omp parallel for schedule(static)
    for (std::size_t t = 0; t < tiles * tiles * tiles; ++t)
      for (std::size_t k = 0; k < per_tile; ++k) {
        const std::size_t i = species * count + t * per_tile + k;
        const std::size_t tt[3] = {t / (tiles * tiles), (t / tiles) % tiles, t % tiles};
        std::array<double, 3> q;
        for (int a = 0; a < 3; ++a) q[a] = (tt[a] + p.glass_points[k][a]) * side + shift;
        const auto psi = interpolate_periodic(g, q);
        const auto psi2 = g2 ? interpolate_periodic(*g2, q) : std::array<double, 3>{0, 0, 0};
        out.x[i] = wrap(q[0] + D * psi[0] + D2 * psi2[0]);
        out.y[i] = wrap(q[1] + D * psi[1] + D2 * psi2[1]);
        out.z[i] = wrap(q[2] + D * psi[2] + D2 * psi2[2]);
        out.vx[i] = vfac * (D * psi[0] + f2_over_f * D2 * psi2[0]);
        out.vy[i] = vfac * (D * psi[1] + f2_over_f * D2 * psi2[1]);
        out.vz[i] = vfac * (D * psi[2] + f2_over_f * D2 * psi2[2]);
        out.type[i] = species == 0 ? 1 : 0;
        out.id[i] = i + 1;
        out.mass[i] = species == 0 ? m_dm : m_gas;
        out.u[i] = species == 0 ? 0.0 : u_gas;
      }
  }
  return out;
}

}  // namespace

Particles make_cosmo_ics(const CosmoIcParams& p, const cosmology::Params& c, const Units& units,
                         const DisplacementGrid* parent, DisplacementGrid* grid) {
  LinearSpectrum spec = p.table.empty() ? LinearSpectrum::power_law(p.spectral_index)
                                        : LinearSpectrum::table(p.table);
  spec.normalise(p.r_8, p.sigma_8);
  auto power = [&spec](double k) { return spec(k); };
  const int level = parent ? parent->level + 1 : 1;
  // The level's particle spacing, sub-box corner and the displacement at its particles.
  double cell = p.box / p.n;
  std::array<double, 3> origin{0, 0, 0};
  std::array<std::array<Grid, 3>, 2> psi;  // dark matter, gas
  DisplacementGrid local;
  DisplacementGrid* grid_used = grid ? grid : &local;
  DisplacementGrid second;  // 2LPT: psi2 on the level-1 storage layout
  std::array<std::array<Grid, 3>, 2> psi2;
  if (!parent && !grid && p.glass_points.empty() && p.lpt == 1) {
    const GaussianField field = gaussian_field(p.n, p.box, power, p.seed);
    psi[0] = displacement(field, 0.0);
    if (p.gas) psi[1] = displacement(field, -0.5);  // gas at the cell corners
  } else {
    DisplacementGrid g;
    if (!parent) {
      const GaussianField field = gaussian_field(p.n, p.box, power, p.seed);
      g = level1_grid(field);
      if (p.lpt == 2) {
        second = g;
        second.psi = displacement(second_order_source(field), -0.5, 2);
        if (p.glass_points.empty()) {
          psi2[0] = level_particles(second, 1);
          if (p.gas) psi2[1] = level_particles(second, 0);
        }
      }
    } else {
      cell = parent->spacing;
      origin = child_origin(*parent, p.center, p.origin + ": cosmo_ics.center");
      // The new modes only: those at or above the parent's Nyquist wavenumber pi / (2 cell).
      const double k_parent = std::numbers::pi / (2 * cell);
      g = child_grid(*parent, origin,
                     gaussian_field(p.n, p.n * cell, power, level_seed(p.seed, level), k_parent));
    }
    if (p.glass_points.empty()) {
      psi[0] = level_particles(g, 1);
      if (p.gas) psi[1] = level_particles(g, 0);
    }
    *grid_used = std::move(g);
  }
  const cosmology::Background bg(c.densities);
  const cosmology::Growth growth(bg);
  const double a = c.a_begin();
  const auto gr = growth.at(a);
  // Peculiar velocity per unit displacement, and GADGET's snapshot velocity v / sqrt(a).
  const double vfac = a * bg.hubble(a) * gr.f / std::sqrt(a);
  // 2LPT: D2 = -3/7 D^2 Omega_m(a)^(-1/143), f2 = 2 Omega_m(a)^(6/11) (Bouchet et al. 1995).
  const double om_a = bg.omega_m_at(a);
  const double D2 = p.lpt == 2 ? -3.0 / 7.0 * gr.D * gr.D * std::pow(om_a, -1.0 / 143) : 0.0;
  const double f2_over_f = 2 * std::pow(om_a, 6.0 / 11) / gr.f;
  const double rho_crit = bg.critical_density(units.G);
  const double vcell = cell * cell * cell;
  const double m_gas = p.gas ? c.omega_b * rho_crit * vcell : 0.0;
  const double m_dm =
      (p.gas ? c.densities.omega_m - c.omega_b : c.densities.omega_m) * rho_crit * vcell;
  // k_B / m_p in cgs, u = k T / ((gamma - 1) mu m_p), converted to internal (velocity^2).
  constexpr double kBoverMp = 1.380649e-16 / 1.67262192e-24;
  const double u_gas = kBoverMp * p.temperature / ((p.gamma - 1) * p.mu) /
                       (units.velocity_in_cm_per_s * units.velocity_in_cm_per_s);

  if (!p.glass_points.empty())
    return glass_particles(p, *grid_used, p.lpt == 2 ? &second : nullptr, gr.D, D2, f2_over_f, vfac,
                           c.densities.omega_m, c.omega_b, rho_crit, u_gas);
  Particles out;
  const std::size_t n = static_cast<std::size_t>(p.n);
  auto wrap = [L = p.box](double v) {
    v -= L * std::floor(v / L);
    return v >= L ? v - L : v;
  };
  std::uint64_t id = 1;
  for (int species = 0; species < (p.gas ? 2 : 1); ++species) {
    const double shift = species == 0 ? 0.0 : -0.5;  // gas at the cell corners
    const auto& ps = psi[species];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t cidx = (i * n + j) * n + k;
          const double q[3] = {origin[0] + (i + 0.5 + shift) * cell,
                               origin[1] + (j + 0.5 + shift) * cell,
                               origin[2] + (k + 0.5 + shift) * cell};
          double d[3] = {gr.D * ps[0][cidx], gr.D * ps[1][cidx], gr.D * ps[2][cidx]};
          double v[3] = {vfac * d[0], vfac * d[1], vfac * d[2]};
          if (p.lpt == 2)
            for (int ax = 0; ax < 3; ++ax) {
              const double d2 = D2 * psi2[species][ax][cidx];
              d[ax] += d2;
              v[ax] += vfac * f2_over_f * d2;
            }
          const std::uint8_t type = species == 0 ? 1 : 0;
          out.push_back(type, id++, species == 0 ? m_dm : m_gas,
                        {wrap(q[0] + d[0]), wrap(q[1] + d[1]), wrap(q[2] + d[2])},
                        {v[0], v[1], v[2]});
          if (species == 1) out.u.back() = u_gas;
        }
  }
  return out;
}

}  // namespace multizoom::ics
