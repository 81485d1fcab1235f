#pragma once
/// Direct summation with Plummer softening: O(N_sources x N_targets), OpenMP over targets,
/// vectorised over sources, double precision. The reference against which faster solvers are
/// tested.
#include "multizoom/gravity/gravity.hpp"

namespace multizoom::gravity {

/// Plummer-softened direct summation in an isolated (non-periodic) space.
class DirectSummation final : public Solver {
 public:
  /// G and eps from the parameters.
  explicit DirectSummation(const Params& p) : G_(p.G), eps2_(p.softening * p.softening) {}
  /// Computes accelerations and potentials on `t` from `s` by summing every pair.
  void compute(const Sources& s, const Targets& t) const override;
  /// "direct".
  std::string name() const override { return "direct"; }

 private:
  double G_;
  double eps2_;
};

/// Creates the solver the parameters select (direct summation for now; the tree solver joins here).
std::unique_ptr<Solver> make_solver(const Params& p);

}  // namespace multizoom::gravity
