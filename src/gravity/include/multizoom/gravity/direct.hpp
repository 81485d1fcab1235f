#pragma once
/// Direct summation with Plummer (or cubic-spline) softening: O(N_sources x N_targets), OpenMP over
/// targets, vectorised over sources, double precision. The reference against which the tree is
/// tested. In a periodic cube every pair takes the nearest image (Plummer-softened) plus the Ewald
/// correction interpolated from the table; the particle's own images and the background add the
/// self-potential G m xi / L (xi = 2.8372975).
#include <memory>

#include "multizoom/gravity/ewald.hpp"
#include "multizoom/gravity/gravity.hpp"

namespace multizoom::gravity {

/// Plummer-softened direct summation, isolated or periodic (Ewald).
class DirectSummation final : public Solver {
 public:
  /// G, eps and the box from the parameters (the Ewald table is loaded when periodic).
  explicit DirectSummation(const Params& p);
  /// Computes accelerations and potentials on `t` from `s` by summing every pair.
  void compute(const Sources& s, const Targets& t) const override;
  /// "direct".
  std::string name() const override { return "direct"; }

 private:
  void compute_periodic(const Sources& s, const Targets& t) const;
  double G_;
  double eps2_;
  double hinv_;  // 1 / spline support (0: Plummer)
  double box_;
  std::shared_ptr<EwaldTable> ewald_;
};

/// Creates the solver that `p.method` selects ("tree" or "direct").
std::unique_ptr<Solver> make_solver(const Params& p);

}  // namespace multizoom::gravity
