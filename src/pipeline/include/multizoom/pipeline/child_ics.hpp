#pragma once
/// Initial conditions of a zoom level made from its parent's (`ics: from_parent`): the parent's
/// particles in and near the region, split by `refine` (zoom::split_particles without
/// virialisation, so that the velocity field is the parent's), keeping the children that fall
/// inside the region. Gas densities and smoothing lengths come from the parent file where given,
/// else from sph::compute_density; density and energy gradients from zoom::sph_gradients; dark
/// matter is sized by its mean density.
#include <array>
#include <cstdint>

#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/density.hpp"
#include "multizoom/zoom/region.hpp"

namespace multizoom::pipeline {

/// How a child level's ICs are made from its parent's.
struct ChildIcParams {
  int refine = 8;               ///< children per parent particle (1, 8, 27, ...)
  zoom::Region region;          ///< the zoom region (top-level frame)
  std::array<double, 3> box{};  ///< the top-level box (periodic sides, else zero)
  sph::DensityParams density;   ///< for gas without densities
  double G = 1.0;               ///< Newton's constant (passed to the splitter)
  std::uint64_t seed = 1;       ///< random rotations of the children
};

/// What make_child_ics did.
struct ChildIcStats {
  std::size_t parents = 0;          ///< parent particles split (in or near the region)
  std::size_t children = 0;         ///< children kept inside the region
  bool densities_computed = false;  ///< the parent's gas had no densities: computed here
};

/// The child ICs of `parent` (modified only by filling missing gas densities). New IDs start above
/// the parent's largest; with refine = 1 particles keep their IDs.
Particles make_child_ics(Particles& parent, const ChildIcParams& prm,
                         ChildIcStats* stats = nullptr);

}  // namespace multizoom::pipeline
