#include "multizoom/core/units.hpp"

#include <fmt/format.h>

namespace multizoom {

Units Units::idealised(double g) {
  Units u;
  u.G = g;
  return u;
}

Units Units::from_cgs(double length_cm, double mass_g, double velocity_cm_s) {
  Units u;
  u.physical = true;
  u.length_in_cm = length_cm;
  u.mass_in_g = mass_g;
  u.velocity_in_cm_per_s = velocity_cm_s;
  const double t = length_cm / velocity_cm_s;
  u.G = kGravityCgs * mass_g * t * t / (length_cm * length_cm * length_cm);
  return u;
}

std::string Units::describe() const {
  if (!physical) return fmt::format("idealised units, G = {}", G);
  return fmt::format("L = {:.6g} cm, M = {:.6g} g, V = {:.6g} cm/s, G = {:.8g}", length_in_cm,
                     mass_in_g, velocity_in_cm_per_s, G);
}

}  // namespace multizoom
