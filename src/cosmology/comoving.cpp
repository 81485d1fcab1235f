#include "multizoom/cosmology/comoving.hpp"

#include <cmath>

namespace multizoom::cosmology {

StepFactors kdk_factors(const Background& bg, double a0, double a_mid, double a1, double gamma) {
  StepFactors s;
  s.a0 = a0;
  s.a_mid = a_mid;
  s.a1 = a1;
  s.kick0 = bg.kick_factor(a0, a_mid);
  s.kick1 = bg.kick_factor(a_mid, a1);
  s.drift = bg.drift_factor(a0, a1);
  s.hydro_kick0 = bg.hydro_kick_factor(a0, a_mid, gamma);
  s.hydro_kick1 = bg.hydro_kick_factor(a_mid, a1, gamma);
  s.energy0 = bg.drift_factor(a0, a_mid);
  s.energy1 = bg.drift_factor(a_mid, a1);
  return s;
}

StepFactors kdk_step(const Background& bg, double a0, double dt, double gamma) {
  return kdk_factors(bg, a0, bg.advance(a0, 0.5 * dt), bg.advance(a0, dt), gamma);
}

double momentum_from_snapshot_velocity(double u, double a) {
  return u * a * std::sqrt(a);
}

double snapshot_velocity_from_momentum(double p, double a) {
  return p / (a * std::sqrt(a));
}

double entropic_energy(double u, double a, double gamma) {
  return u * std::pow(a, 3.0 * (gamma - 1.0));
}

double physical_energy(double u_entropic, double a, double gamma) {
  return u_entropic * std::pow(a, -3.0 * (gamma - 1.0));
}

}  // namespace multizoom::cosmology
