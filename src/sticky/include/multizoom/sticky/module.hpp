#pragma once
/// The `sticky` module: inelastic collisions of cold gas particles, the sticky-particle scheme of
/// the Combes group (Semelin & Combes 2002). Two cold particles collide when, moving on straight
/// lines over the step, they come within sticky.radius while approaching (the swept-sphere test:
/// fast pairs that cross each other within a step are caught). In the pair's centre-of-mass
/// frame the radial relative velocity v_r becomes -beta_r v_r and the tangential one beta_t v_t;
/// momentum is conserved to round-off and mu/2 [(1 - beta_r^2) v_r^2 + (1 - beta_t^2) |v_t|^2]
/// (mu the reduced mass) is dissipated, accumulated into the timeline column E_sticky. Each
/// particle collides at most once per step; pairs are taken in order of their contact time
/// (ties by particle IDs), so the result does not depend on the thread count. docs/sticky.md.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::sticky {

/// Validated parameters of the `sticky` section.
struct Params {
  bool enabled = false;  ///< sticky.enabled
  double radius = 0.1;   ///< collision radius (internal length units; physical in comoving runs)
  double beta_r = 0.7;   ///< restitution of the radial relative velocity
  double beta_t = 0.7;   ///< restitution of the tangential relative velocity
};

/// The `sticky` section.
config::Schema schema();

/// Reads a validated `sticky` section (absent: disabled).
Params parse(const YAML::Node& section);

/// The response of one colliding pair: velocities vi, vj (changed in place), masses, the unit
/// vector n from i to j at contact. Returns the kinetic energy dissipated (the contract's
/// formula). Requires an approaching pair ((vj - vi) . n < 0).
double collide(std::array<double, 3>& vi, std::array<double, 3>& vj, double mi, double mj,
               const std::array<double, 3>& n, double beta_r, double beta_t);

/// The swept-sphere test of one pair: r the separation x_j - x_i at the step's end, d the
/// relative displacement over the step (v_j - v_i times the drift factor). Returns the fraction
/// of the step (0 at its start) at which the pair first comes within `radius` while approaching,
/// and the unit vector from i to j then; negative when it does not.
double contact(const std::array<double, 3>& r, const std::array<double, 3>& d, double radius,
               std::array<double, 3>& n);

/// What one step of collisions did.
struct StepStats {
  std::uint64_t pairs = 0;     ///< candidate pairs that met the swept test
  std::uint64_t collided = 0;  ///< pairs that collided (each particle at most once)
  double dissipated = 0.0;     ///< kinetic energy dissipated
};

/// How collide_step finds the candidate pairs.
enum class Search {
  CellList,  ///< a cell list over the members (cells as wide as the median search radius)
  AllPairs,  ///< every pair (the brute-force reference)
};

/// One step of collisions among the particles `members` of p (indices), in the box `per`, with
/// the drift factor `drift` and the collision radius in the positions' units. `motion` (x, y, z
/// components, indexed by member; null: p's velocities) are the velocities the drift moved the
/// members with (the half-step ones), for the swept test; the response acts on p's velocities,
/// and only on pairs still approaching with them.
StepStats collide_step(Particles& p, std::span<const std::size_t> members, const Periodicity& per,
                       double drift, const Params& prm, double radius,
                       Search search = Search::CellList,
                       const std::array<const double*, 3>& motion = {nullptr, nullptr, nullptr});

/// The sticky module when sticky.enabled (else null).
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::sticky
