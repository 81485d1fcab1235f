#include <fmt/format.h>

#include "multizoom/core/error.hpp"
#include "multizoom/gravity/gravity.hpp"

namespace multizoom::gravity {

config::Section schema() {
  using config::Kind;
  config::Section s{"gravity", {}};
  s.keys.push_back({"enabled", Kind::Bool, "true", false, -INFINITY, INFINITY, false,
                    "self-gravity on or off"});
  s.keys.push_back({"softening", Kind::Double, std::nullopt, true, 0.0, INFINITY, false,
                    "Plummer softening length eps (internal units); required when enabled"});
  s.keys.push_back({"opening_angle", Kind::Double, "0.8", false, 0.0, 2.0, true,
                    "Barnes-Hut opening angle theta (tree solver)"});
  s.keys.push_back({"quadrupole", Kind::Bool, "true", false, -INFINITY, INFINITY, false,
                    "quadrupole moments in the tree expansion (tree solver)"});
  return s;
}

Params parse(const YAML::Node& sec, double G, const std::string& origin) {
  Params p;
  p.enabled = sec["enabled"].as<bool>();
  p.G = G;
  p.opening_angle = sec["opening_angle"].as<double>();
  p.quadrupole = sec["quadrupole"].as<bool>();
  if (sec["softening"]) {
    p.softening = sec["softening"].as<double>();
  } else if (p.enabled) {
    throw InputError(fmt::format("{}: gravity.softening: required key is missing (Plummer softening "
                                 "length; 0 for none) while gravity.enabled is true", origin));
  }
  return p;
}

void compute_self_gravity(const Solver& solver, Particles& p) {
  Sources s{p.x.data(), p.y.data(), p.z.data(), p.mass.data(), p.size()};
  Targets t{p.x.data(), p.y.data(), p.z.data(), p.ax.data(), p.ay.data(), p.az.data(),
            p.pot.data(), p.size(), true};
  solver.compute(s, t);
}

void clear_gravity(Particles& p) {
  for (auto* v : {&p.ax, &p.ay, &p.az, &p.pot}) std::fill(v->begin(), v->end(), 0.0);
}

}  // namespace multizoom::gravity
