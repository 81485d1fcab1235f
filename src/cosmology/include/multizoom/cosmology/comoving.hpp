#pragma once
/// Comoving integration with GADGET's canonical variables: comoving positions x, momenta per unit
/// mass p = a^2 dx/dt. One kick-drift-kick step of cosmic-time length dt from a0:
///   p += g(x)    * kick_factor(a0, a_mid)       + f_hydro * hydro_kick_factor(a0, a_mid)
///   x += p       * drift_factor(a0, a1)
///   forces at a1
///   p += g(x)    * kick_factor(a_mid, a1)       + f_hydro * hydro_kick_factor(a_mid, a1)
/// and the entropic energy of the gas u~ += (du~/dt)_SPH * drift_factor over each half step,
/// with a_mid the scale factor at the middle of the step in cosmic time. g is the comoving
/// gravitational acceleration (G m / r^2 on comoving positions, mean density removed in periodic
/// boxes); see docs/cosmology.md for the hydro terms.
#include "multizoom/cosmology/background.hpp"

namespace multizoom::cosmology {

/// The factors of one KDK step.
struct StepFactors {
  double a0 = 0.0;           ///< scale factor at the start
  double a_mid = 0.0;        ///< at the middle (in cosmic time)
  double a1 = 0.0;           ///< at the end
  double kick0 = 0.0;        ///< int dt / a over the first half
  double kick1 = 0.0;        ///< int dt / a over the second half
  double drift = 0.0;        ///< int dt / a^2 over the whole step
  double hydro_kick0 = 0.0;  ///< int dt / a^(3 (gamma - 1)) over the first half
  double hydro_kick1 = 0.0;  ///< the same over the second half
  double energy0 = 0.0;      ///< int dt / a^2 over the first half (du~/dt of comoving SPH)
  double energy1 = 0.0;      ///< the same over the second half
};

/// The factors of a KDK step through the scale factors a0 <= a_mid <= a1 (gamma for the hydro
/// kicks); for a run loop that keeps its own time grid (e.g. a_k = advance(a_begin, k dt)).
StepFactors kdk_factors(const Background& bg, double a0, double a_mid, double a1, double gamma);

/// The factors of a KDK step of cosmic-time length dt from scale factor a0: a_mid =
/// advance(a0, dt / 2), a1 = advance(a0, dt). Throws RunError when the expansion stops within.
StepFactors kdk_step(const Background& bg, double a0, double dt, double gamma);

/// Canonical momentum per unit mass p = a^2 dx/dt from the velocity stored in GADGET snapshots
/// and ICs, u = sqrt(a) dx/dt (peculiar velocity v = a dx/dt = u sqrt(a)): p = a^(3/2) u.
double momentum_from_snapshot_velocity(double u, double a);

/// The snapshot velocity u = sqrt(a) dx/dt = p / a^(3/2).
double snapshot_velocity_from_momentum(double p, double a);

/// The peculiar velocity v = a dx/dt = p / a.
inline double peculiar_velocity_from_momentum(double p, double a) {
  return p / a;
}

/// The entropic energy a^(3 (gamma - 1)) u that the comoving SPH equations evolve (constant under
/// pure Hubble expansion) from the physical specific internal energy u.
double entropic_energy(double u, double a, double gamma);

/// The physical specific internal energy from the entropic energy.
double physical_energy(double u_entropic, double a, double gamma);

}  // namespace multizoom::cosmology
