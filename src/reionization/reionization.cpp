#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/cosmology/comoving.hpp"
#include "multizoom/reionization/module.hpp"

namespace multizoom::reionization {

namespace {

constexpr std::uint8_t kGas = static_cast<std::uint8_t>(Species::Gas);

// Sub-intervals of a step for the integral of the window times a^(3 (gamma - 1)).
constexpr int kQuadrature = 8;

class Reionization final : public module::Module {
 public:
  Reionization(const module::Frame& frame, const Params& prm)
      : frame_(frame),
        prm_(prm),
        a_start_(1.0 / (1.0 + prm.z_start)),
        a_end_(1.0 / (1.0 + prm.z_end)),
        // erg / g / s to internal specific energy per internal time.
        rate_(prm.heating * frame.units.time_in_s() /
              (frame.units.velocity_in_cm_per_s * frame.units.velocity_in_cm_per_s)) {}
  std::string name() const override { return "reionization"; }
  void resume(module::World& /*w*/, const module::State& s) override {
    given_ = s.get_double("given", 0.0);
  }
  // Cold gas keeps its physical u (phases: no thermal evolution, no expansion cooling), so the
  // heating adds rate dt_w to it, dt_w the part of the step inside the window (the midpoint
  // rule on kQuadrature sub-intervals: only the sub-interval holding an edge is approximate);
  // in the run's variable, u~ += a1^(3 (gamma - 1)) rate dt_w.
  void sources(module::World& w, const module::Interval& iv) override {
    if (iv.a1 <= a_start_ || iv.a0 >= a_end_) return;
    const double h = (iv.t1 - iv.t0) / kQuadrature;
    double inside = 0.0;
    for (int k = 0; k < kQuadrature; ++k) {
      const double a = frame_.a_of(iv.t0 + (k + 0.5) * h);
      if (a > a_start_ && a < a_end_) inside += h;
    }
    if (inside == 0.0) return;
    const double du = rate_ * inside * std::pow(iv.a1, 3.0 * (frame_.gamma - 1.0));
    Particles& p = w.particles();
    given_ += parallel_sum(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
      if (p.type[i] != kGas || p.phase[i] == 0) return 0.0;
      p.u[i] += du;
      return p.mass[i] * du;
    });
  }
  double energy_added(const Particles& /*p*/) const override { return given_; }
  std::vector<std::string> columns() const override { return {"E_reion"}; }
  void column_values(const Particles& /*p*/, std::vector<double>& out) const override {
    out.push_back(given_);
  }
  void parameters(module::Parameters& out) const override {
    out.numbers.emplace_back("ReionizationZStart", prm_.z_start);
    out.numbers.emplace_back("ReionizationZEnd", prm_.z_end);
    out.numbers.emplace_back("ReionizationHeating", prm_.heating);
  }
  void save(module::State& s) override { s.set("given", given_); }

 private:
  const module::Frame& frame_;
  Params prm_;
  double a_start_, a_end_, rate_;
  double given_ = 0.0;
};

}  // namespace

config::Schema schema() {
  using config::Kind;
  const double inf = std::numeric_limits<double>::infinity();
  config::Schema s;
  s.add({"reionization",
         {config::key("enabled", Kind::Bool, "false",
                      "heating of the cold gas during reionization (comoving runs, physical "
                      "units)"),
          config::key("z_start", Kind::Double, "15", "heating starts at this redshift", 0.0, inf),
          config::key("z_end", Kind::Double, "6", "heating ends at this redshift (below z_start)",
                      0.0, inf),
          config::key("heating_erg_per_g_s", Kind::Double, "7.0e-5",
                      "heating rate of the cold gas [erg / g / s] (7e-5: about 2 eV per hydrogen "
                      "atom from z = 15 to 6)",
                      0.0, inf)}});
  return s;
}

Params parse(const YAML::Node& s) {
  Params p;
  if (!s) return p;
  p.enabled = s["enabled"].as<bool>();
  p.z_start = s["z_start"].as<double>();
  p.z_end = s["z_end"].as<double>();
  p.heating = s["heating_erg_per_g_s"].as<double>();
  return p;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& /*p*/) {
  const Params prm = parse(used["reionization"]);
  if (!prm.enabled) return nullptr;
  if (!frame.comoving())
    throw InputError(fmt::format(
        "{}: reionization.enabled: needs a comoving run (cosmology.enabled: true): the heating "
        "window is in redshift",
        frame.origin));
  frame.require_physical_units("reionization");
  if (!(prm.z_end < prm.z_start))
    throw InputError(fmt::format("{}: reionization.z_end: {} must be below z_start ({})",
                                 frame.origin, prm.z_end, prm.z_start));
  const YAML::Node ph = used["phases"];
  if (!(ph && ph["enabled"] && ph["enabled"].as<bool>()))
    throw InputError(fmt::format(
        "{}: reionization.enabled: needs phases.enabled: true (it heats the cold gas until it "
        "turns warm; without the phases nothing turns warm and the heating would not stop)",
        frame.origin));
  return std::make_unique<Reionization>(frame, prm);
}

}  // namespace multizoom::reionization
