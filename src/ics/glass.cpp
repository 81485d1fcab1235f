#include "multizoom/ics/glass.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "multizoom/core/error.hpp"
#include "multizoom/core/memory.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/ics/random.hpp"

namespace multizoom::ics {

config::Section glass_schema() {
  using config::Kind;
  config::Section s{"glass", {}};
  auto pos = [](std::string name, std::string dflt, std::string help, double max = INFINITY) {
    return config::key(std::move(name), Kind::Double, std::move(dflt), std::move(help), 0, max,
                       true);
  };
  s.keys.push_back(config::key("n", Kind::Int, std::nullopt,
                               "number of particles (or give n_side; default 16^3)", 2, 2e9));
  s.keys.push_back(
      config::key("n_side", Kind::Int, std::nullopt, "n = n_side^3 particles", 2, 1250));
  s.keys.push_back(pos("box", "1.0", "side of the periodic cube"));
  s.keys.push_back(pos("mass", "1.0", "total mass"));
  s.keys.push_back(config::key("seed", Kind::Int, "1", "seed of the random load", 0));
  s.keys.push_back(config::key("max_steps", Kind::Int, "200", "most relaxation steps", 0, 1e6));
  s.keys.push_back(pos("target_power", "1e-4", "stop when P(k_min) n is below this"));
  s.keys.push_back(config::key("target_width", Kind::Double, "0.0",
                               "and the nearest-neighbour std / mean below this (0: no condition)",
                               0, 1));
  s.keys.push_back(pos("softening", "0.1", "Plummer softening in units of the mean spacing", 10));
  s.keys.push_back(pos("step", "1.0", "move C a with C in units of 1 / (4 pi G rho)", 2));
  s.keys.push_back(
      pos("max_move", "0.25", "largest move per step in units of the mean spacing", 1));
  s.keys.push_back(pos("opening_angle", "0.5", "tree opening angle theta", 1.5));
  s.keys.push_back(
      config::key("species", Kind::String, "dark_matter", "dark_matter (PartType1) or gas (0)"));
  s.keys.push_back(config::key("u", Kind::Double, "0.0", "gas: internal energy per unit mass", 0));
  return s;
}

GlassParams parse_glass(const YAML::Node& s, const std::string& origin) {
  GlassParams p;
  if (s["n"] && s["n_side"])
    throw InputError(
        fmt::format("{}: glass.n_side: give either glass.n or glass.n_side, not both", origin));
  if (s["n"]) p.n = s["n"].as<std::uint64_t>();
  if (s["n_side"]) {
    const std::uint64_t k = s["n_side"].as<std::uint64_t>();
    p.n = k * k * k;
  }
  check_memory(static_cast<double>(p.n), 3 * kParticleBytes, s["n"] ? "glass.n" : "glass.n_side",
               origin);
  p.box = s["box"].as<double>();
  p.mass = s["mass"].as<double>();
  p.seed = s["seed"].as<std::uint64_t>();
  p.max_steps = s["max_steps"].as<int>();
  p.target_power = s["target_power"].as<double>();
  p.target_width = s["target_width"].as<double>();
  p.softening = s["softening"].as<double>();
  p.step = s["step"].as<double>();
  p.max_move = s["max_move"].as<double>();
  p.opening_angle = s["opening_angle"].as<double>();
  const std::string sp = s["species"].as<std::string>();
  if (sp != "gas" && sp != "dark_matter")
    throw InputError(
        fmt::format("{}: glass.species: must be gas or dark_matter, got '{}'", origin, sp));
  p.gas = sp == "gas";
  p.u = s["u"].as<double>();
  if (!p.gas && p.u != 0)
    throw InputError(
        fmt::format("{}: glass.u: an internal energy needs glass.species: gas", origin));
  return p;
}

namespace {

// The uniform random load: IDs 1..n, equal masses, at rest.
Particles random_load(const GlassParams& g) {
  Random rng(g.seed);
  Particles p;
  const double m = g.mass / static_cast<double>(g.n);
  const auto type = static_cast<std::uint8_t>(g.gas ? Species::Gas : Species::DarkMatter);
  for (std::uint64_t i = 0; i < g.n; ++i) {
    const double x = g.box * rng.uniform(), y = g.box * rng.uniform(), z = g.box * rng.uniform();
    p.push_back(type, i + 1, m, {x, y, z}, {0, 0, 0});
  }
  if (g.gas)
    for (double& u : p.u) u = g.u;
  return p;
}

// One overdamped step: x -= C a_attractive (a repulsive move), each move capped at `cap`.
void move(Particles& p, double C, double cap, double L) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double dx = -C * p.ax[i], dy = -C * p.ay[i], dz = -C * p.az[i];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (d > cap) {
      const double f = cap / d;
      dx *= f;
      dy *= f;
      dz *= f;
    }
    p.x[i] = wrap_into_box(p.x[i] + dx, L);
    p.y[i] = wrap_into_box(p.y[i] + dy, L);
    p.z[i] = wrap_into_box(p.z[i] + dz, L);
  }
}

}  // namespace

Particles make_glass(const GlassParams& g, GlassReport* report,
                     const std::function<void(const GlassStep&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Particles p = random_load(g);
  const double L = g.box;
  const std::size_t n = p.size();
  const double spacing = L / std::cbrt(static_cast<double>(n));
  const double rho = g.mass / (L * L * L);
  // G cancels in C a; the solver uses G = 1.
  gravity::Params gp;
  gp.G = 1.0;
  gp.softening = g.softening * spacing;
  gp.opening_angle = g.opening_angle;
  gp.box = L;
  const auto solver = gravity::make_solver(gp);
  const double C = g.step / (4.0 * std::numbers::pi * gp.G * rho);
  const double cap = g.max_move * spacing;
  int steps = 0;
  bool converged = false;
  // Measures the state after `steps` steps, reports it and says whether the targets are met.
  auto check = [&] {
    GlassStep st{steps, low_k_power(p.x.data(), p.y.data(), p.z.data(), n, L, 1)[0].mean, -1, 0};
    bool ok = st.power_kmin < g.target_power;
    if (g.target_width > 0) {
      st.width = nearest_neighbour_stats(p.x.data(), p.y.data(), p.z.data(), n, L).relative_width();
      ok = ok && st.width < g.target_width;
    }
    st.seconds = elapsed();
    if (progress) progress(st);
    return ok;
  };
  while (!(converged = check()) && steps < g.max_steps) {
    gravity::compute_self_gravity(*solver, p);
    move(p, C, cap, L);
    ++steps;
  }
  gravity::clear_gravity(p);
  if (report) {
    report->steps = steps;
    report->converged = converged;
    report->spacing = spacing;
    report->power = low_k_power(p.x.data(), p.y.data(), p.z.data(), n, L, 4);
    report->neighbours = nearest_neighbour_stats(p.x.data(), p.y.data(), p.z.data(), n, L);
    report->seconds = elapsed();
  }
  return p;
}

}  // namespace multizoom::ics
