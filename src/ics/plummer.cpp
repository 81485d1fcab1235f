#include "multizoom/ics/plummer.hpp"

#include <cmath>
#include <numbers>

#include "multizoom/ics/random.hpp"

namespace multizoom::ics {

config::Section plummer_schema() {
  using config::Kind;
  config::Section s{"plummer", {}};
  auto k = [](std::string name, Kind kind, std::string dflt, std::string help, double min,
              bool excl) {
    return config::key(std::move(name), kind, std::move(dflt), std::move(help), min, INFINITY,
                       excl);
  };
  s.keys.push_back(k("n", Kind::Int, "1024", "number of particles", 1, false));
  s.keys.push_back(k("mass", Kind::Double, "1.0", "total mass", 0, true));
  s.keys.push_back(k("scale_radius", Kind::Double, "0.5890486225480862",
                     "Plummer scale radius a (default 3 pi / 16: Henon units)", 0, true));
  s.keys.push_back(k("truncation", Kind::Double, "20.0", "outer radius in units of a", 1, true));
  s.keys.push_back(k("seed", Kind::Int, "1", "random seed", 0, false));
  return s;
}

Particles make_plummer(const PlummerParams& prm) {
  Random rng(prm.seed);
  Particles p;
  const double m = prm.mass / static_cast<double>(prm.n);
  const double a = prm.scale_radius;
  const double vscale = std::sqrt(prm.G * prm.mass / a);
  // Fraction of mass inside the truncation radius; sample X in (0, Xmax).
  const double rt = prm.truncation;
  const double xmax = rt * rt * rt / std::pow(1.0 + rt * rt, 1.5);
  auto isotropic = [&](double len) -> std::array<double, 3> {
    const double cth = 2.0 * rng.uniform() - 1.0;
    const double sth = std::sqrt(std::max(0.0, 1.0 - cth * cth));
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    return {len * sth * std::cos(phi), len * sth * std::sin(phi), len * cth};
  };
  for (std::uint64_t i = 0; i < prm.n; ++i) {
    const double X = xmax * rng.uniform_open();
    const double r = 1.0 / std::sqrt(std::pow(X, -2.0 / 3.0) - 1.0);  // in units of a
    // Speed in units of the local escape speed: g(q) = q^2 (1 - q^2)^3.5, max 0.1 (von Neumann).
    double q = 0;
    while (true) {
      q = rng.uniform();
      const double g = q * q * std::pow(1.0 - q * q, 3.5);
      if (0.1 * rng.uniform() < g) break;
    }
    const double vesc = std::sqrt(2.0) * std::pow(1.0 + r * r, -0.25);
    const auto pos = isotropic(r * a);
    const auto vel = isotropic(q * vesc * vscale);
    p.push_back(static_cast<std::uint8_t>(Species::DarkMatter), i + 1, m, pos, vel);
  }
  // Centre-of-mass frame.
  double c[6] = {0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    c[0] += p.x[i];
    c[1] += p.y[i];
    c[2] += p.z[i];
    c[3] += p.vx[i];
    c[4] += p.vy[i];
    c[5] += p.vz[i];
  }
  const double inv = 1.0 / static_cast<double>(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] -= c[0] * inv;
    p.y[i] -= c[1] * inv;
    p.z[i] -= c[2] * inv;
    p.vx[i] -= c[3] * inv;
    p.vy[i] -= c[4] * inv;
    p.vz[i] -= c[5] * inv;
  }
  return p;
}

double plummer_energy(double G, double M, double a) {
  // Total energy E = W / 2 (virial equilibrium) with W = -3 pi G M^2 / (32 a).
  return -3.0 * std::numbers::pi * G * M * M / (64.0 * a);
}

}  // namespace multizoom::ics
