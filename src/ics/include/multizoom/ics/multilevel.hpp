#pragma once
/// Multi-level Zel'dovich initial conditions (Semelin & Combes, section 4.1): level L covers a
/// cube of side L0 / 2^(L-1) with n^3 particles (8 times the mass resolution of level L - 1). Each
/// level stores its linear (z = 0) displacement on a storage grid of (2n)^3 points spaced half
/// its particle spacing; the next level reads it at its own particles (which sit on that grid:
/// the sub-box origin is snapped to it, so no interpolation there), interpolates it to the points
/// of its own storage grid between them (4-point cubic at mid-points), and adds the displacement
/// of the new modes only: a Gaussian field on the (periodic) sub-box whose modes with
/// max(|k_x|, |k_y|, |k_z|) below the parent's Nyquist wavenumber are zeroed. The cost per level
/// is that of one level, so the total is linear in the number of levels.
#include <array>
#include <cstdint>
#include <string>

#include "multizoom/ics/zeldovich.hpp"

namespace multizoom::ics {

/// A level's stored displacement: psi (linear, z = 0, one grid per axis, row-major
/// (i cells + j) cells + l) at the points origin + (i, j, l) spacing.
struct DisplacementGrid {
  int level = 1;                   ///< zoom level (1: the whole periodic box)
  int n = 0;                       ///< particles per side of the level
  int cells = 0;                   ///< storage points per side (2 n)
  double spacing = 0;              ///< storage spacing: half the level's particle spacing
  std::array<double, 3> origin{};  ///< the level's sub-box corner (top-level frame)
  double box = 0;                  ///< side L0 of the top-level periodic box
  bool periodic = false;           ///< the grid wraps (level 1 only)
  std::array<Grid, 3> psi;         ///< displacement per axis
  /// Side of the level's sub-box (n particle spacings).
  double side() const { return cells * spacing; }
};

/// The level-1 storage grid of the periodic realisation `f` (the whole box, origin 0): psi at
/// j L / (2n), exact (zero-padded transform).
DisplacementGrid level1_grid(const GaussianField& f);

/// The origin of the child sub-box of `parent` centred nearest `center` (top-level frame; the
/// periodic image nearest the parent's centre is used), snapped so that the child's particles
/// sit on the parent's storage points. Throws InputError (`what` names the key) when the sub-box
/// does not lie inside a non-periodic parent's region with a margin of 1.5 child spacings.
std::array<double, 3> child_origin(const DisplacementGrid& parent, std::array<double, 3> center,
                                   const std::string& what);

/// The white-noise seed of level `level` for the configured seed (level 1 keeps it; deeper
/// levels get a mixed one, so that the same configured seed gives independent small scales).
std::uint64_t level_seed(std::uint64_t seed, int level);

/// The child level's storage grid: the parent's displacement at the child's points (read where
/// they coincide with the parent's points, 4-point cubic at mid-points) plus `small`, the
/// realisation of the new modes on the child's sub-box (origin `origin`, side n parent storage
/// spacings, modes below the parent's Nyquist wavenumber zeroed).
DisplacementGrid child_grid(const DisplacementGrid& parent, const std::array<double, 3>& origin,
                            const GaussianField& small);

/// The displacement at the level's particles, n^3 per axis: `parity` 1 for the particles at the
/// cell centres origin + (i + 1/2) d (odd storage points), 0 for the cell corners origin + i d.
std::array<Grid, 3> level_particles(const DisplacementGrid& g, int parity);

/// psi at an arbitrary point x (top-level frame) of a periodic (level-1) storage grid, by
/// tricubic Lagrange interpolation (4 points per axis): for particles off the grid (glass bases).
std::array<double, 3> interpolate_periodic(const DisplacementGrid& g,
                                           const std::array<double, 3>& x);

}  // namespace multizoom::ics
