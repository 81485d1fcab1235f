#pragma once
/// Splitting a parent-resolution particle into refine = k^3 child particles (paper section 2.2.1):
/// the children fill the parent's volume V = m / rho on a k^3 sub-lattice, randomly rotated, and
/// are moved along each rotated axis by the quantiles of the local linear density profile, so
/// that their number density follows rho and its gradient; internal energies and densities follow
/// the recorded gradients. Inflowing particles get a velocity dispersion that makes their clump
/// of children virialised (2 K = |W|), with zero net momentum; ghosts keep the recorded velocity.
#include <cstdint>
#include <vector>

#include "multizoom/core/particles.hpp"

namespace multizoom::zoom {

/// How particles are split.
struct SplitParams {
  int refine = 8;           ///< children per parent: 1, 8, 27, ... (k^3)
  double dispersion = 1.0;  ///< fraction of the virial velocity dispersion given to a clump
  double G = 1.0;           ///< Newton's constant (for the virial dispersion)
  double dm_density =
      0.0;                 ///< density that gives the volume of particles without one (dark matter)
  std::uint64_t seed = 1;  ///< random seed
};

/// The cube root of `refine` when it is a perfect cube (1, 8, 27, ...), else 0.
int refine_side(int refine);

/// Splits every particle of `in`; `grad` holds 6 values per particle (grad rho, grad u), or is
/// empty (no gradients). `stream` decorrelates the random rotations of different calls (e.g. the
/// step number). New particles take IDs next_id, next_id + 1, ... and record the parent's ID in
/// parent_id; with refine = 1 particles are copied unchanged (IDs kept). With `virialise`, a
/// clump's children get the velocity dispersion of SplitParams::dispersion. Accelerations and
/// du/dt are copied from the parent.
Particles split_particles(const Particles& in, const std::vector<double>& grad,
                          const SplitParams& prm, std::uint64_t stream, bool virialise,
                          std::uint64_t& next_id);

}  // namespace multizoom::zoom
