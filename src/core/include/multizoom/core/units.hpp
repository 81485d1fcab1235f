#pragma once
/// Internal unit system. Either a physical system (length, mass and velocity in cgs, G derived) or
/// an idealised one where only the value of G is given (e.g. G = 1 for N-body units).
#include <string>

namespace multizoom {

/// Newton's constant in cgs (CODATA 2018).
inline constexpr double kGravityCgs = 6.67430e-8;

/// The unit system of a run; written into every snapshot.
struct Units {
  bool physical = false;              ///< true when the cgs units below are meaningful
  double length_in_cm = 1.0;          ///< internal length unit in cm (1 in idealised units)
  double mass_in_g = 1.0;             ///< internal mass unit in g (1 in idealised units)
  double velocity_in_cm_per_s = 1.0;  ///< internal velocity unit in cm/s (1 in idealised units)
  double G = 1.0;                     ///< Newton's constant in internal units

  /// Internal time unit in seconds (length / velocity).
  double time_in_s() const { return length_in_cm / velocity_in_cm_per_s; }
  /// Idealised units with the given G.
  static Units idealised(double g);
  /// Physical units from cgs values; G is derived from kGravityCgs.
  static Units from_cgs(double length_cm, double mass_g, double velocity_cm_s);
  /// One-line description for logs.
  std::string describe() const;
};

}  // namespace multizoom
