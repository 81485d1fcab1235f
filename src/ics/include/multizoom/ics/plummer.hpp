#pragma once
/// Equilibrium Plummer sphere (Aarseth, Henon & Wielen 1974): positions from the inverted
/// cumulative mass profile, speeds from the isotropic distribution function by rejection sampling,
/// then shifted to the centre-of-mass frame.
#include <cstdint>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/particles.hpp"

namespace multizoom::ics {

/// Parameters of a Plummer sphere.
struct PlummerParams {
  std::uint64_t n = 1024;                    ///< particle count
  double mass = 1.0;                         ///< total mass M
  double scale_radius = 0.5890486225480862;  ///< Plummer scale a (3 pi / 16: Henon units)
  double truncation = 20.0;                  ///< particles sampled only inside truncation * a
  double G = 1.0;                            ///< Newton's constant
  std::uint64_t seed = 1;                    ///< random seed
};

/// The `plummer` section of `multizoom ic plummer`.
config::Section plummer_schema();

/// Samples the sphere as dark-matter particles (type 1) with IDs 1..n.
Particles make_plummer(const PlummerParams& p);

/// Analytic total energy of an untruncated Plummer sphere: E = W / 2 = -3 pi G M^2 / (64 a)
/// (W = -3 pi G M^2 / (32 a)); -1/4 in Henon units (G = M = 1, a = 3 pi / 16).
double plummer_energy(double G, double M, double a);

}  // namespace multizoom::ics
