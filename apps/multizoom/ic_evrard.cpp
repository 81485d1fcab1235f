// `multizoom ic evrard`: the Evrard collapse of an isolated cold gas sphere.
#include "ic_kinds.hpp"
#include "multizoom/core/memory.hpp"
#include "multizoom/ics/evrard.hpp"

namespace multizoom::app {

IcKind ic_evrard() {
  IcKind k;
  k.name = "evrard";
  k.help = "Evrard collapse: static isolated gas sphere, rho ~ 1/r, u = 0.05 G M / R";
  k.sections = [] { return std::vector<config::Section>{ics::evrard_schema()}; };
  k.make = [](const YAML::Node& used, const std::string& origin) {
    ics::EvrardParams p;
    const YAML::Node e = used["evrard"];
    p.n = e["n"].as<std::uint64_t>();
    check_memory(static_cast<double>(p.n), 2 * kParticleBytes, "evrard.n", origin);
    p.mass = e["mass"].as<double>();
    p.radius = e["radius"].as<double>();
    p.u = e["u"].as<double>();
    p.G = used["units"]["G"].as<double>();
    IcResult r;
    r.particles = ics::make_evrard(p);
    r.info.with_gravity = false;
    r.info.numbers = {{"EvrardMass", p.mass}, {"EvrardRadius", p.radius}};
    return r;
  };
  return k;
}

}  // namespace multizoom::app
