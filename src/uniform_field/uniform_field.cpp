#include <fmt/format.h>

#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/uniform_field/module.hpp"

namespace multizoom::uniform_field {

namespace {

// sum_i m_i g . x_i (in a fixed order: deterministic).
double work_potential(const Particles& p, const std::array<double, 3>& g) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += p.mass[i] * (g[0] * p.x[i] + g[1] * p.y[i] + g[2] * p.z[i]);
  return s;
}

class UniformField final : public module::Module {
 public:
  explicit UniformField(const Params& prm) : g_(prm.acceleration) {}
  std::string name() const override { return "uniform_field"; }
  // The reference of the work: after the Morton sort of a fresh run (the sum's order is that of
  // every later row, so W(0) = 0 exactly); a restart without saved state (the module switched on
  // at the restart) measures the work from there.
  void after_initial_forces(module::World& w, double /*t*/) override {
    w0_ = work_potential(w.particles(), g_);
  }
  void resume(module::World& w, const module::State& s) override {
    w0_ = s.get_double("initial_work_potential", work_potential(w.particles(), g_));
  }
  // a_i += g for every target (accumulated after gravity).
  void add_forces(double /*t*/, const module::Targets& tg) override {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(tg.n);
    const double gx = g_[0], gy = g_[1], gz = g_[2];
#pragma omp parallel for simd schedule(static) if (n > kParallelThreshold)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      tg.ax[i] += gx;
      tg.ay[i] += gy;
      tg.az[i] += gz;
    }
  }
  double energy_added(const Particles& p) const override {
    return work_potential(p, g_) - w0_;
  }
  std::vector<std::string> columns() const override {
    return {"W_uniform_field"};
  }
  void column_values(const Particles& p, std::vector<double>& out) const override {
    out.push_back(energy_added(p));
  }
  void parameters(module::Parameters& out) const override {
    out.numbers.emplace_back("UniformFieldX", g_[0]);
    out.numbers.emplace_back("UniformFieldY", g_[1]);
    out.numbers.emplace_back("UniformFieldZ", g_[2]);
  }
  void save(module::State& s) override {
    s.set("initial_work_potential", w0_);
  }

 private:
  std::array<double, 3> g_;
  double w0_ = 0.0;  // sum m g . x at the start
};

}  // namespace

config::Schema schema() {
  using config::Kind;
  config::Schema s;
  s.add(
      {"uniform_field",
       {config::key("enabled", Kind::Bool, "false", "a uniform external gravitational field"),
        config::key(
            "acceleration", Kind::Triple, "[0, 0, 0]",
            "its acceleration [gx, gy, gz] (internal units; one number g: [g, g, g], as for every "
            "3-vector key)")}});
  return s;
}

Params parse(const YAML::Node& section) {
  Params p;
  p.enabled = section["enabled"].as<bool>();
  const YAML::Node a = section["acceleration"];
  if (a.IsSequence())
    for (int d = 0; d < 3; ++d) p.acceleration[d] = a[d].as<double>();
  else
    p.acceleration = {a.as<double>(), a.as<double>(), a.as<double>()};
  return p;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& /*p*/) {
  if (!used["uniform_field"]) return nullptr;  // section absent: off
  const Params prm = parse(used["uniform_field"]);
  if (!prm.enabled) return nullptr;
  if (frame.periodic)
    throw InputError(fmt::format(
        "{}: uniform_field.enabled: a uniform field needs an isolated box (box.periodic is true: "
        "the potential -g . x is not periodic)",
        frame.origin));
  if (frame.comoving())
    throw InputError(
        fmt::format("{}: uniform_field.enabled: not available in comoving runs (cosmology.enabled)",
                    frame.origin));
  return std::make_unique<UniformField>(prm);
}

}  // namespace multizoom::uniform_field
