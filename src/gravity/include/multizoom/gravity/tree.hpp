#pragma once
/// Barnes-Hut tree gravity: an octree rebuilt at every call from Morton-sorted copies of the
/// sources, monopole + traceless quadrupole moments, a walk per group of nearby targets that builds
/// interaction lists evaluated by vectorised single-precision kernels, Plummer softening, and for
/// periodic cubes the Ewald method (nearest images in the walk plus a tabulated correction).
/// See docs/gravity.md.
#include <memory>

#include "multizoom/gravity/ewald.hpp"
#include "multizoom/gravity/gravity.hpp"

namespace multizoom::gravity {

/// Counters of the last tree computation (for benchmarks and logs).
struct TreeStats {
  double build_s = 0;  ///< wall seconds: sort, octree, moments, groups
  double walk_s = 0;   ///< wall seconds: walks, kernels and the Ewald correction
  double ewald_s = 0;  ///< of walk_s, the Ewald correction (thread seconds / threads)
  std::uint64_t cell_interactions = 0;      ///< target-node interactions
  std::uint64_t particle_interactions = 0;  ///< target-particle interactions
  std::uint64_t nodes = 0, groups = 0;      ///< tree size
};

/// The tree solver.
class TreeSolver final : public Solver {
 public:
  /// Builds the solver; for a periodic box (p.box > 0) the Ewald table is loaded or computed.
  explicit TreeSolver(const Params& p);
  ~TreeSolver() override;
  /// Computes accelerations and potentials on `t` from `s`.
  void compute(const Sources& s, const Targets& t) const override;
  /// "tree".
  std::string name() const override { return "tree"; }
  /// Counters of the last compute().
  const TreeStats& stats() const { return stats_; }

 private:
  Params p_;
  std::unique_ptr<EwaldTable> ewald_;
  mutable TreeStats stats_;
};

}  // namespace multizoom::gravity
