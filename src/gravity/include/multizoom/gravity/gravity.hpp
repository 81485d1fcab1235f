#pragma once
/// The gravity interface: a Solver computes, for a set of target points, the acceleration and
/// potential due to a set of source masses. Sources and targets are separate views so that a solver
/// can walk a subset of the particles (e.g. only those outside a zoom region) for arbitrary points
/// (e.g. the nodes of a tidal-field grid). Direct summation is the reference implementation.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/particles.hpp"

namespace multizoom::gravity {

/// How the tree decides to open a node.
enum class Opening {
  Geometric,  ///< Barnes-Hut: accept when d > s / theta + delta (delta: centre-of-mass offset)
  Relative,   ///< GADGET: accept when G M s^2 / d^4 <= tolerance |a_old| (and d clears the cell)
};

/// Validated parameters of the `gravity` section.
struct Params {
  bool enabled = true;     ///< gravity on or off
  double G = 1.0;          ///< Newton's constant in internal units (from the `units` section)
  double softening = 0.0;  ///< softening length eps (Plummer, or Plummer-equivalent for spline)
  bool spline = false;     ///< cubic-spline softening with support h = 2.8 eps (else Plummer)
  std::string method = "tree";           ///< "tree" or "direct"
  double opening_angle = 0.8;            ///< tree opening angle theta (geometric criterion)
  Opening opening = Opening::Geometric;  ///< opening criterion
  double tolerance = 0.005;              ///< relative criterion tolerance alpha
  bool quadrupole = true;    ///< quadrupole moments in the tree expansion (else monopole only)
  int leaf_size = 24;        ///< most particles in a tree leaf
  int group_size = 128;      ///< most targets sharing one tree walk
  double box = 0.0;          ///< periodic cube side (0: isolated); set from the `box` section
  int ewald_table = 32;      ///< Ewald correction table intervals per axis on [0, L/2]
  double ewald_cut = 0.125;  ///< correction summed over nodes of side <= ewald_cut * L
};

/// Spline support per Plummer-equivalent softening length (GADGET's convention: h = 2.8 eps gives
/// the same potential minimum -G m / eps as Plummer softening).
inline constexpr double kSplineFactor = 2.8;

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
  /// When true, ax/ay/az hold the previous accelerations on entry (the relative opening criterion
  /// uses their magnitude; otherwise it starts with a geometric pass).
  bool previous_valid = false;
};

/// A gravity solver. Implementations: DirectSummation (the reference) and TreeSolver.
class Solver {
 public:
  virtual ~Solver() = default;
  /// Computes accelerations and potentials on `t` from `s`.
  virtual void compute(const Sources& s, const Targets& t) const = 0;
  /// Short name for logs ("direct", "tree").
  virtual std::string name() const = 0;
};

/// Self-gravity of a particle set: fills p.ax, p.ay, p.az, p.pot with `solver`. When
/// `previous_valid`, the accelerations on entry are those of the previous step.
void compute_self_gravity(const Solver& solver, Particles& p, bool previous_valid = false);

/// The section's parameters as snapshot /Parameters strings (SofteningKernel, GravitySolver).
std::vector<std::pair<std::string, std::string>> header_strings(const Params& p,
                                                                const Solver& solver);

/// Sets accelerations and potentials to zero (gravity disabled).
void clear_gravity(Particles& p);

}  // namespace multizoom::gravity
