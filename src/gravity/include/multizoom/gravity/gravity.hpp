#pragma once
/// The gravity interface: a Solver computes, for a set of target points, the acceleration and
/// potential due to a set of source masses. Sources and targets are separate views so that a solver
/// can walk a subset of the particles (e.g. only those outside a zoom region) for arbitrary points
/// (e.g. the nodes of a tidal-field grid). Direct summation is the reference implementation.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <memory>
#include <string>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/particles.hpp"

namespace multizoom::gravity {

/// Validated parameters of the `gravity` section.
struct Params {
  bool enabled = true;         ///< gravity on or off
  double G = 1.0;              ///< Newton's constant in internal units (from the `units` section)
  double softening = 0.0;      ///< Plummer softening length eps (phi = -G m / sqrt(r^2 + eps^2))
  double opening_angle = 0.8;  ///< tree opening angle theta (used by the tree solver)
  bool quadrupole = true;      ///< tree multipole order (used by the tree solver)
};

/// The `gravity` section of the configuration schema.
config::Section schema();

/// Reads a validated `gravity` section; G comes from the unit system. Throws InputError on
/// cross-key inconsistencies (softening missing while gravity is enabled).
Params parse(const YAML::Node& section, double G, const std::string& origin);

/// Read-only view of source masses (structure of arrays).
struct Sources {
  const double* x = nullptr;  ///< positions
  const double* y = nullptr;
  const double* z = nullptr;
  const double* m = nullptr;  ///< masses
  std::size_t n = 0;          ///< count
};

/// View of target points and where their results go (structure of arrays). Results are
/// overwritten, not accumulated.
struct Targets {
  const double* x = nullptr;  ///< positions
  const double* y = nullptr;
  const double* z = nullptr;
  double* ax = nullptr;  ///< accelerations (output)
  double* ay = nullptr;
  double* az = nullptr;
  double* pot = nullptr;  ///< potentials (output)
  std::size_t n = 0;      ///< count
  /// When true, target i is source i and skips its own contribution (self-gravity).
  bool same_as_sources = false;
};

/// A gravity solver. Implementations: DirectSummation (reference); the tree comes next.
class Solver {
 public:
  virtual ~Solver() = default;
  /// Computes accelerations and potentials on `t` from `s`.
  virtual void compute(const Sources& s, const Targets& t) const = 0;
  /// Short name for logs ("direct", "tree").
  virtual std::string name() const = 0;
};

/// Self-gravity of a particle set: fills p.ax, p.ay, p.az, p.pot with `solver`.
void compute_self_gravity(const Solver& solver, Particles& p);

/// Sets accelerations and potentials to zero (gravity disabled).
void clear_gravity(Particles& p);

}  // namespace multizoom::gravity
