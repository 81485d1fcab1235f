// `multizoom ic plummer`: an equilibrium Plummer sphere.
#include "ic_kinds.hpp"
#include "multizoom/core/memory.hpp"
#include "multizoom/ics/plummer.hpp"

namespace multizoom::app {

IcKind ic_plummer() {
  IcKind k;
  k.name = "plummer";
  k.help = "equilibrium Plummer sphere (dark matter)";
  k.sections = [] { return std::vector<config::Section>{ics::plummer_schema()}; };
  k.make = [](const YAML::Node& used, const std::string& origin) {
    ics::PlummerParams p;
    const YAML::Node pl = used["plummer"];
    p.n = pl["n"].as<std::uint64_t>();
    check_memory(static_cast<double>(p.n), 2 * kParticleBytes, "plummer.n", origin);
    p.mass = pl["mass"].as<double>();
    p.scale_radius = pl["scale_radius"].as<double>();
    p.truncation = pl["truncation"].as<double>();
    p.seed = pl["seed"].as<std::uint64_t>();
    p.G = used["units"]["G"].as<double>();
    IcResult r;
    r.particles = ics::make_plummer(p);
    r.info.with_gravity = false;
    r.info.numbers = {{"PlummerScaleRadius", p.scale_radius}, {"PlummerMass", p.mass}};
    return r;
  };
  return k;
}

}  // namespace multizoom::app
