#include <fmt/format.h>

#include "multizoom/core/error.hpp"
#include "multizoom/none/module.hpp"

namespace multizoom::none {

namespace {

// Each verb in the order the driver calls it (docs/step.md), doing nothing.
class NoneModule final : public module::Module {
 public:
  NoneModule(const Params& prm, const module::Frame& f) : prm_(prm), f_(f) {}
  std::string name() const override { return "none"; }
  // Fresh run: set up state, open files in f_.out_dir.
  void start(module::World& /*w*/, double /*t*/) override {}
  // Restart: restore what save() stored.
  void resume(module::World& /*w*/, const module::State& /*s*/) override {}
  // Particles leaving a region: w.remove_if(...).
  void after_drift(module::World& /*w*/, const module::Interval& /*iv*/) override {}
  // Take particles out of SPH (cold gas).
  void select_sph(const Particles& /*p*/, std::vector<std::size_t>& /*members*/) const override {}
  // External accelerations: tg.ax[i] += ... for i < tg.n.
  void add_forces(double /*t*/, const module::Targets& /*tg*/) override {}
  // True when limit_steps() limits the step (the run then takes adaptive steps).
  bool limits_steps() const override { return false; }
  // Per-particle step limits: dt_max[i] = std::min(dt_max[i], ...).
  void limit_steps(const Particles& /*p*/, std::span<double> /*dt_max*/) override {}
  // Source terms over [iv.t0, iv.t1]: cooling, heating, star formation (w.change_type),
  // feedback (w.neighbours().get("gas", ...)), random numbers from CounterRandom::keyed.
  void sources(module::World& /*w*/, const module::Interval& /*iv*/) override {}
  // After a complete step: records, inflow (w.add with IDs from w.ids()).
  void after_step(module::World& /*w*/, const module::Interval& /*iv*/) override {}
  // A fresh run's first forces are computed (and the particles in Morton order): a first record.
  void after_initial_forces(module::World& /*w*/, double /*t*/) override {}
  // Before snapshot `index` at time t: groups on the fly, derived fields.
  void at_output(module::World& /*w*/, std::size_t /*index*/, double /*t*/) override {}
  // Timeline columns (cumulative energies, masses) and their values, in the same order.
  std::vector<std::string> columns() const override { return {}; }
  void column_values(const Particles& /*p*/, std::vector<double>& /*out*/) const override {}
  // The net energy added (the energy check watches E_total minus the sum over modules).
  double energy_added(const Particles& /*p*/) const override { return 0.0; }
  // False when mass or energy crosses the boundary uncounted (the energy check is then off).
  bool closed() const override { return true; }
  // Header parameters of snapshots.
  void parameters(module::Parameters& /*out*/) const override {}
  // Checkpoint state: s.set("key", value).
  void save(module::State& /*s*/) override {}
  // Flush files, print a summary.
  void finish(module::World& /*w*/) override {}

 private:
  Params prm_;
  const module::Frame& f_;
};

}  // namespace

config::Schema schema() {
  config::Schema s;
  s.add({"none", {config::key("enabled", config::Kind::Bool, "false", "the template module")}});
  return s;
}

Params parse(const YAML::Node& section, const std::string& /*origin*/) {
  Params p;
  p.enabled = section["enabled"].as<bool>();
  return p;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& /*p*/) {
  if (!used["none"]) return nullptr;  // section absent: off
  const Params prm = parse(used["none"], frame.origin);
  if (!prm.enabled) return nullptr;
  return std::make_unique<NoneModule>(prm, frame);
}

}  // namespace multizoom::none
