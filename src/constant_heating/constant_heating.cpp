#include <fmt/format.h>

#include "multizoom/constant_heating/module.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"

namespace multizoom::constant_heating {

namespace {

class ConstantHeating final : public module::Module {
 public:
  explicit ConstantHeating(const Params& prm) : rate_(prm.rate) {}
  std::string name() const override { return "constant_heating"; }
  void resume(module::World& /*w*/, const module::State& s) override {
    injected_ = s.get_double("injected", 0.0);
  }
  // u += rate (t1 - t0) on the gas; the injected energy summed in particle order.
  void sources(module::World& w, const module::Interval& iv) override {
    Particles& p = w.particles();
    const double du = rate_ * (iv.t1 - iv.t0);
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
    constexpr std::uint8_t gas = static_cast<std::uint8_t>(Species::Gas);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (p.type[i] == gas) p.u[i] += du;
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == gas) e += p.mass[i] * du;
    injected_ += e;
  }
  double energy_added(const Particles& /*p*/) const override {
    return injected_;
  }
  std::vector<std::string> columns() const override {
    return {"E_heating"};
  }
  void column_values(const Particles& /*p*/, std::vector<double>& out) const override {
    out.push_back(injected_);
  }
  void parameters(module::Parameters& out) const override {
    out.numbers.emplace_back("ConstantHeatingRate", rate_);
  }
  void save(module::State& s) override {
    s.set("injected", injected_);
  }

 private:
  double rate_;
  double injected_ = 0.0;  // sum m du since the start
};

}  // namespace

config::Schema schema() {
  using config::Kind;
  config::Schema s;
  s.add({"constant_heating",
         {config::key("enabled", Kind::Bool, "false", "constant heating du/dt of the gas"),
          config::key("rate", Kind::Double, "0.0",
                      "du/dt per unit mass (internal units of energy per mass per time)", 0.0)}});
  return s;
}

Params parse(const YAML::Node& section) {
  Params p;
  p.enabled = section["enabled"].as<bool>();
  p.rate = section["rate"].as<double>();
  return p;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& /*p*/) {
  if (!used["constant_heating"]) return nullptr;  // section absent: off
  const Params prm = parse(used["constant_heating"]);
  if (!prm.enabled) return nullptr;
  if (frame.comoving())
    throw InputError(fmt::format(
        "{}: constant_heating.enabled: not available in comoving runs (cosmology.enabled): the "
        "run's energy variable is the entropic u~ there",
        frame.origin));
  return std::make_unique<ConstantHeating>(prm);
}

}  // namespace multizoom::constant_heating
