#include "multizoom/cooling/module.hpp"

#include <fmt/format.h>

#include <cmath>

#include "multizoom/config/schema.hpp"
#include "multizoom/cooling/kwh96.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/cosmology/comoving.hpp"

namespace multizoom::cooling {

namespace {

constexpr std::uint8_t kGas = static_cast<std::uint8_t>(Species::Gas);

class Cooling final : public module::Module {
 public:
  Cooling(const module::Frame& frame, const Params& prm) : th_(frame, prm) {}
  std::string name() const override { return "cooling"; }
  void resume(module::World& /*w*/, const module::State& s) override {
    radiated_ = s.get_double("radiated", 0.0);
  }
  // Each warm gas particle cools over [t0, t1] at its density at t1 (the forces' density) and the
  // scale factor a1, from its energy after the second kick.
  void sources(module::World& w, const module::Interval& iv) override {
    Particles& p = w.particles();
    const Thermodynamics::Epoch ep = th_.epoch(iv.a1);
    const double dt = (iv.t1 - iv.t0) * th_.seconds();
    radiated_ += parallel_sum(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
      if (p.type[i] != kGas || p.phase[i] != 0 || !(p.rho[i] > 0)) return 0.0;
      const double e0 = th_.energy_cgs(p.u[i], ep);
      const double c = th_.cooling_coefficient(p.rho[i], ep);
      const double e1 = th_.table().cool(e0, c, p.metallicity[i], dt);
      if (e1 == e0) return 0.0;
      const double u1 = std::min(p.u[i], th_.run_energy(e1, ep));  // never heats (round-off)
      const double lost = p.mass[i] * (p.u[i] - u1);
      p.u[i] = u1;
      return lost;
    });
  }
  double energy_added(const Particles& /*p*/) const override { return -radiated_; }
  std::vector<std::string> columns() const override { return {"E_radiated"}; }
  void column_values(const Particles& /*p*/, std::vector<double>& out) const override {
    out.push_back(radiated_);
  }
  void parameters(module::Parameters& out) const override {
    out.strings.emplace_back("CoolingModel", model_name(th_.table().model()));
    out.numbers.emplace_back("CoolingHydrogenFraction", th_.table().hydrogen_fraction());
    out.numbers.emplace_back("CoolingSolarMetallicity", th_.table().solar_metallicity());
  }
  void save(module::State& s) override { s.set("radiated", radiated_); }

 private:
  Thermodynamics th_;
  double radiated_ = 0.0;  // sum m (u_before - u_after), the run's variables
};

}  // namespace

config::Schema schema() {
  using config::Kind;
  config::Schema s;
  s.add({"cooling",
         {config::key("enabled", Kind::Bool, "false",
                      "radiative cooling of the warm gas (needs physical units)"),
          config::key("model", Kind::String, "kwh96",
                      "kwh96 (primordial H+He in collisional equilibrium, Katz, Weinberg & "
                      "Hernquist 1996) or wss09 (Wiersma, Schaye & Smith 2009 CIE table: H+He "
                      "plus metals scaled by Z / solar_metallicity)"),
          config::key("hydrogen_fraction", Kind::Double, "0.76",
                      "hydrogen mass fraction X (helium n_He / n_H = (1 - X) / (4 X))", 0.0, 1.0,
                      true),
          config::key("solar_metallicity", Kind::Double, "0.0129",
                      "solar metal mass fraction of the wss09 metal scaling (Wiersma et al. "
                      "2009's solar abundances)",
                      0.0, 1.0, true)}});
  return s;
}

Params parse(const YAML::Node& s, const std::string& origin) {
  Params p;
  if (!s) return p;
  p.enabled = s["enabled"].as<bool>();
  const std::string m = s["model"].as<std::string>();
  if (!parse_model(m, p.model)) {
    const std::string c = config::closest(m, {"kwh96", "wss09"});
    throw InputError(
        fmt::format("{}: cooling.model: '{}' is not one of kwh96, wss09{}", origin, m,
                    c.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", c)));
  }
  p.hydrogen_fraction = s["hydrogen_fraction"].as<double>();
  p.solar_metallicity = s["solar_metallicity"].as<double>();
  return p;
}

Thermodynamics::Thermodynamics(const module::Frame& frame, const Params& prm)
    : table_(prm.model, prm.hydrogen_fraction, prm.solar_metallicity),
      u_cgs_(frame.units.velocity_in_cm_per_s * frame.units.velocity_in_cm_per_s),
      rho_cgs_(frame.units.mass_in_g /
               (frame.units.length_in_cm * frame.units.length_in_cm * frame.units.length_in_cm)),
      t_s_(frame.units.time_in_s()),
      gamma_(frame.gamma),
      comoving_(frame.comoving()) {}

Thermodynamics::Epoch Thermodynamics::epoch(double a) const {
  Epoch ep;
  if (comoving_) {
    // The factors of cosmology::physical_energy and entropic_energy, evaluated once.
    ep.to_physical = cosmology::physical_energy(1.0, a, gamma_);
    ep.to_entropic = cosmology::entropic_energy(1.0, a, gamma_);
    ep.a3 = a * a * a;
  }
  return ep;
}

double Thermodynamics::cooling_coefficient(double rho, const Epoch& ep) const {
  const double r = rho * rho_cgs_ / ep.a3;
  const double x = table_.hydrogen_fraction() / kProtonMass;
  return x * x * r;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& /*p*/) {
  const Params prm = parse(used["cooling"], frame.origin);
  if (!prm.enabled) return nullptr;
  frame.require_physical_units("cooling");
  return std::make_unique<Cooling>(frame, prm);
}

}  // namespace multizoom::cooling
