#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "multizoom/cooling/module.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/phases/module.hpp"
#include "multizoom/sph/hydro.hpp"

namespace multizoom::phases {

namespace {

constexpr std::uint8_t kGas = static_cast<std::uint8_t>(Species::Gas);
constexpr std::uint8_t kStar = static_cast<std::uint8_t>(Species::Stars);

bool section_enabled(const YAML::Node& used, const char* name) {
  const YAML::Node s = used[name];
  return s && s["enabled"] && s["enabled"].as<bool>();
}

class Phases final : public module::Module {
 public:
  Phases(const module::Frame& frame, const Params& prm, const YAML::Node& used)
      : frame_(frame), prm_(prm) {
    if (frame.units.physical) th_.emplace(frame, cooling::parse(used["cooling"], frame.origin));
    for (const Model& m : kModels)
      if (*m.column && !section_enabled(used, m.section)) zero_columns_.emplace_back(m.column);
    if (frame.periodic) per_.box = frame.box;
  }
  std::string name() const override { return "phases"; }

  // A fresh run: the ICs' gas sorted into the phases by temperature, and the cold density.
  void start(module::World& w, double t) override {
    if (prm_.enabled) transitions(w.particles(), frame_.a_of(t));
    cold_density(w.particles());
  }
  // The first half kick used the cold particles' SPH rates of the force computation in which
  // they were still warm (the partners' share of those pair forces was applied too: momentum and
  // energy stay conserved); from now on they have none. Cold gas has no thermal evolution: in
  // comoving runs its physical u is kept over the step, i.e. the entropic u~ = a^(3 (gamma - 1)) u
  // grows by (a1 / a0)^(3 (gamma - 1)) (the gas does not cool with the expansion).
  void after_drift(module::World& w, const module::Interval& iv) override {
    Particles& p = w.particles();
    const double grow =
        frame_.comoving() ? std::pow(iv.a1 / iv.a0, 3.0 * (frame_.gamma - 1.0)) : 1.0;
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (p.type[i] == kGas && p.phase[i] != 0) {
        p.hax[i] = p.hay[i] = p.haz[i] = 0.0;
        p.dudt[i] = 0.0;
        p.u[i] *= grow;
      }
  }
  // Cold gas is not SPH.
  void select_sph(const Particles& p, std::vector<std::size_t>& members) const override {
    std::size_t w = 0;
    for (std::size_t i : members)
      if (p.phase[i] == 0) members[w++] = i;
    members.resize(w);
  }
  // After every other source term (cooling, heating, collisions): the transitions at t1, then
  // the kernel density of the cold phase.
  void sources(module::World& w, const module::Interval& iv) override {
    if (prm_.enabled) transitions(w.particles(), iv.a1);
    cold_density(w.particles());
  }
  void at_output(module::World& w, std::size_t /*index*/, double t) override {
    if (!th_) return;
    Particles& p = w.particles();
    const cooling::Thermodynamics::Epoch ep = th_->epoch(frame_.a_of(t));
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      p.temperature[i] = p.type[i] == kGas ? th_->temperature(p.u[i], ep) : 0.0;
  }
  std::vector<std::string> columns() const override {
    std::vector<std::string> c = {"M_warm", "M_cold", "M_star"};
    c.insert(c.end(), zero_columns_.begin(), zero_columns_.end());
    return c;
  }
  void column_values(const Particles& p, std::vector<double>& out) const override {
    const Masses m = masses(p);
    out.push_back(m.warm);
    out.push_back(m.cold);
    out.push_back(m.star);
    for (std::size_t k = 0; k < zero_columns_.size(); ++k) out.push_back(0.0);
  }
  std::string progress(const Particles& p) const override {
    const Masses m = masses(p);
    const double tot = m.warm + m.cold + m.star;
    if (!(tot > 0)) return {};
    return fmt::format("warm {:.3f} cold {:.3f} stars {:.3f}", m.warm / tot, m.cold / tot,
                       m.star / tot);
  }
  void parameters(module::Parameters& out) const override {
    out.numbers.emplace_back("PhasesOn", prm_.enabled ? 1.0 : 0.0);
    out.numbers.emplace_back("ColdTemperature", prm_.cold_temperature);
    out.strings.emplace_back("PhaseConvention",
                             "Phase 0 warm (SPH), 1 cold (sticky particles; Density and "
                             "SmoothingLength: the kernel density of the cold phase)");
    if (th_) out.datasets = {"Metallicity", "Temperature"};
  }

 private:
  struct Masses {
    double warm = 0, cold = 0, star = 0;
  };
  Masses masses(const Particles& p) const {
    const auto n = static_cast<std::ptrdiff_t>(p.size());
    Masses m;
    m.warm = frame_.comm.sum(parallel_sum(n, [&](std::ptrdiff_t i) {
      return p.type[i] == kGas && p.phase[i] == 0 ? p.mass[i] : 0.0;
    }));
    m.cold = frame_.comm.sum(parallel_sum(n, [&](std::ptrdiff_t i) {
      return p.type[i] == kGas && p.phase[i] != 0 ? p.mass[i] : 0.0;
    }));
    m.star = frame_.comm.sum(
        parallel_sum(n, [&](std::ptrdiff_t i) { return p.type[i] == kStar ? p.mass[i] : 0.0; }));
    return m;
  }

  // Warm at or below the threshold turns cold, cold above it turns warm (u, mass, momentum and
  // metals unchanged: the thermal energy stays in E_therm, so no energy is created or lost).
  void transitions(Particles& p, double a) {
    if (!th_) return;
    const double u_cold = th_->run_energy_of_temperature(prm_.cold_temperature, a);
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (p.type[i] != kGas) continue;
      const std::uint8_t ph = p.u[i] <= u_cold ? 1 : 0;
      p.phase[i] = ph;
    }
  }

  // The kernel density and support radius of every cold particle among the cold particles (the
  // SPH density loop on the cold set alone, with the run's kernel and neighbour number).
  void cold_density(Particles& p) {
    cold_.clear();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == kGas && p.phase[i] != 0) cold_.push_back(i);
    if (cold_.empty()) return;
    const sph::DensityStats st = sph::density_of(p, cold_, per_, frame_.density, ws_);
    if (st.not_converged > 0 && !warned_) {
      warned_ = true;  // once per run: a sparse cold phase stays sparse for many steps
      std::fprintf(stderr,
                   "warning: the cold-phase density of %zu of %zu cold particles stopped at "
                   "hydro.max_iterations (too few cold neighbours within half the box, or "
                   "coincident particles); their SmoothingLength is the last bracket's\n",
                   st.not_converged, cold_.size());
    }
  }

  const module::Frame& frame_;
  Params prm_;
  std::optional<cooling::Thermodynamics> th_;
  std::vector<std::string> zero_columns_;
  Periodicity per_;
  std::vector<std::size_t> cold_;
  sph::HydroWorkspace ws_;
  bool warned_ = false;
};

}  // namespace

config::Schema schema() {
  using config::Kind;
  config::Schema s;
  s.add({"phases",
         {config::key("enabled", Kind::Bool, "false",
                      "the warm (SPH) and cold (sticky) gas phases (needs physical units)"),
          config::key("cold_temperature_K", Kind::Double, "1.0e4",
                      "warm gas at or below this temperature [K] becomes cold; cold gas above it "
                      "becomes warm",
                      0.0, std::numeric_limits<double>::infinity(), true)}});
  return s;
}

Params parse(const YAML::Node& s) {
  Params p;
  if (!s) return p;
  p.enabled = s["enabled"].as<bool>();
  p.cold_temperature = s["cold_temperature_K"].as<double>();
  return p;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p) {
  const Params prm = parse(used["phases"]);
  bool any = false;
  for (const Model& m : kModels) any = any || section_enabled(used, m.section);
  bool cold = false;
  for (std::size_t i = 0; i < p.size() && !cold; ++i) cold = p.type[i] == kGas && p.phase[i] != 0;
  if (!any && !cold) return nullptr;
  if (prm.enabled) frame.require_physical_units("phases");
  return std::make_unique<Phases>(frame, prm, used);
}

}  // namespace multizoom::phases
