// `multizoom ic cosmo`: Zel'dovich initial conditions for a cosmological box.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "ic_kinds.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/cosmology/params.hpp"
#include "multizoom/ics/cosmo_ics.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::app {

namespace {

// The attributes of /Displacement (docs/ics.md, "Multi-level ICs").
const std::vector<std::string> kGridAttributes = {
    "Level", "N", "Cells", "Spacing", "Origin", "BoxSize", "Periodic", "Sigma8", "SpectralIndex"};

io::ExtraGroup grid_group(const ics::DisplacementGrid& g, const ics::CosmoIcParams& p) {
  io::ExtraGroup e;
  e.group = "Displacement";
  e.dataset = "Grid";
  e.rows = static_cast<std::uint64_t>(g.cells) * g.cells * g.cells;
  e.cols = 3;
  e.data.resize(3 * e.rows);
  for (std::uint64_t i = 0; i < e.rows; ++i)
    for (int a = 0; a < 3; ++a) e.data[3 * i + a] = g.psi[a][i];
  e.attributes = {{"Level", {double(g.level)}},
                  {"N", {double(g.n)}},
                  {"Cells", {double(g.cells)}},
                  {"Spacing", {g.spacing}},
                  {"Origin", {g.origin[0], g.origin[1], g.origin[2]}},
                  {"BoxSize", {g.box}},
                  {"Periodic", {g.periodic ? 1.0 : 0.0}},
                  {"Sigma8", {p.sigma_8}},
                  {"SpectralIndex", {p.table.empty() ? p.spectral_index : NAN}}};
  return e;
}

// The parent level's storage grid, checked against this level's configuration.
ics::DisplacementGrid read_parent(const ics::CosmoIcParams& p, const std::string& origin) {
  const io::ExtraGroup e = io::read_extra_group(p.parent, "Displacement", "Grid", kGridAttributes);
  auto attr = [&](const std::string& name) -> const std::vector<double>& {
    for (const auto& [k, v] : e.attributes)
      if (k == name) return v;
    throw InputError(fmt::format("{}: /Displacement attribute {} missing", p.parent, name));
  };
  ics::DisplacementGrid g;
  g.level = static_cast<int>(attr("Level").at(0));
  g.n = static_cast<int>(attr("N").at(0));
  g.cells = static_cast<int>(attr("Cells").at(0));
  g.spacing = attr("Spacing").at(0);
  g.box = attr("BoxSize").at(0);
  g.periodic = attr("Periodic").at(0) != 0;
  const auto& o = attr("Origin");
  if (o.size() != 3 || g.cells != 2 * g.n || g.level < 1 || !(g.spacing > 0) ||
      e.rows != static_cast<std::uint64_t>(g.cells) * g.cells * g.cells || e.cols != 3)
    throw InputError(
        fmt::format("{}: /Displacement: inconsistent Grid shape or attributes "
                    "(Level, N, Cells, Spacing, Origin)",
                    p.parent));
  g.origin = {o[0], o[1], o[2]};
  auto mismatch = [&](const char* key, double mine, double theirs) {
    if (std::abs(mine - theirs) > 1e-12 * std::max(std::abs(mine), std::abs(theirs)))
      throw InputError(
          fmt::format("{}: cosmo_ics.{}: {:g} differs from the parent level's {:g} "
                      "({}: every level has the same {})",
                      origin, key, mine, theirs, p.parent, key));
  };
  mismatch("n", p.n, g.n);
  mismatch("box", p.box, g.box);
  mismatch("sigma_8", p.sigma_8, attr("Sigma8").at(0));
  const double si = attr("SpectralIndex").at(0);
  if (p.table.empty() == std::isnan(si))
    throw InputError(fmt::format("{}: cosmo_ics.table: the parent level ({}) was made with {}",
                                 origin, p.parent, std::isnan(si) ? "a table" : "a power law"));
  if (p.table.empty()) mismatch("spectral_index", p.spectral_index, si);
  for (int a = 0; a < 3; ++a) g.psi[a].resize(e.rows);
  for (std::uint64_t i = 0; i < e.rows; ++i)
    for (int a = 0; a < 3; ++a) g.psi[a][i] = e.data[3 * i + a];
  return g;
}

}  // namespace

IcKind ic_cosmo() {
  IcKind k;
  k.name = "cosmo";
  k.help = "Zel'dovich ICs from a Gaussian random field (dark matter and gas) at z_begin";
  k.sections = [] {
    return std::vector<config::Section>{ics::cosmo_ics_schema(), cosmology::schema()};
  };
  k.make = [](const YAML::Node& used, const std::string& origin) {
    const std::string base = std::filesystem::absolute(origin).parent_path().string();
    ics::CosmoIcParams p = ics::parse_cosmo_ics(used["cosmo_ics"], origin, base);
    if (!p.glass.empty()) {
      const io::Snapshot s = io::read_snapshot(p.glass);
      const double L = s.info.box[0];
      if (!(L > 0) || s.info.box[1] != L || s.info.box[2] != L || s.particles.size() == 0)
        throw InputError(
            fmt::format("{}: cosmo_ics.glass: {} has no particles or no cubic "
                        "/Header/BoxSize",
                        origin, p.glass));
      for (std::size_t i = 0; i < s.particles.size(); ++i)
        p.glass_points.push_back(
            {s.particles.x[i] / L, s.particles.y[i] / L, s.particles.z[i] / L});
    }
    const Units units = ics::gadget_cosmological_units(used["cosmology"]["h"].as<double>());
    // The ICs need a valid expanding model whether or not the run will integrate comoving.
    YAML::Node section = YAML::Clone(used["cosmology"]);
    section["enabled"] = true;
    const cosmology::Params c = cosmology::parse(section, units, origin);
    IcResult r;
    ics::DisplacementGrid parent, grid;
    if (!p.parent.empty()) parent = read_parent(p, origin);
    const bool keep = p.store_displacement || !p.parent.empty();
    r.particles = ics::make_cosmo_ics(p, c, units, p.parent.empty() ? nullptr : &parent,
                                      keep ? &grid : nullptr);
    const int level = p.parent.empty() ? 1 : parent.level + 1;
    r.info.units = units;
    r.info.time = c.a_begin();
    r.info.redshift = c.z_begin;
    r.info.box = {p.box, p.box, p.box};
    r.info.with_gravity = false;
    r.info.header_numbers = {{"Omega0", c.densities.omega_m},
                             {"OmegaLambda", c.densities.omega_lambda},
                             {"OmegaBaryon", c.omega_b},
                             {"HubbleParam", c.h}};
    r.info.numbers = {{"ComovingIntegrationOn", 1.0},
                      {"Omega0", c.densities.omega_m},
                      {"OmegaLambda", c.densities.omega_lambda},
                      {"OmegaBaryon", c.omega_b},
                      {"HubbleParam", c.h},
                      {"Sigma8", p.sigma_8},
                      {"SpectralIndex", p.spectral_index},
                      {"InitialRedshift", c.z_begin},
                      {"GasTemperature", p.temperature},
                      {"Seed", static_cast<double>(p.seed)},
                      {"ZoomLevel", level},
                      {"GlassTiles", p.glass.empty() ? 0 : p.glass_tiles},
                      {"LptOrder", p.lpt}};
    if (keep) {
      r.info.numbers.push_back({"SubBoxOriginX", grid.origin[0]});
      r.info.numbers.push_back({"SubBoxOriginY", grid.origin[1]});
      r.info.numbers.push_back({"SubBoxOriginZ", grid.origin[2]});
      r.info.numbers.push_back({"SubBoxSide", grid.side()});
    }
    if (p.store_displacement) r.info.extra.push_back(grid_group(grid, p));
    r.info.strings = {{"PowerSpectrum", p.table.empty() ? "power law" : p.table},
                      {"ParentLevel", p.parent.empty() ? "none" : p.parent},
                      {"ParticleBase", p.glass.empty() ? "grid" : p.glass},
                      {"LevelSeed", std::to_string(ics::level_seed(p.seed, level))},
                      {"VelocityConvention", "GADGET: Velocities = peculiar v / sqrt(a)"},
                      {"LengthUnit", "Mpc/h (comoving)"},
                      {"MassUnit", "1e10 Msun/h"}};
    return r;
  };
  return k;
}

}  // namespace multizoom::app
