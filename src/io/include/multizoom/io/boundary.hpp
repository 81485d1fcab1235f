#pragma once
/// Zoom boundary files: what a parent run records, step by step, for a child run confined to a
/// cubic sub-region (docs/multizoom.md gives the layout). A recording is a folder of files
/// `boundary_STEP.hdf5`, each holding consecutive steps and written atomically, so that a killed
/// run loses nothing already flushed.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/core/units.hpp"

namespace multizoom::io {

/// The /Header of every boundary file of one recording.
struct BoundaryHeader {
  std::array<double, 3> lo{};   ///< region corner: the region is [lo, lo + size)^3
  double size = 0;              ///< region side
  int grid = 0;                 ///< tidal-grid nodes per side, at lo + i size / (grid - 1)
  std::array<double, 3> box{};  ///< the parent's box (top-level frame and units)
  bool periodic = false;        ///< the parent's box is periodic
  bool comoving = false;        ///< times are cosmic times, velocities momenta a^2 dx/dt
  double mean_density = 0;      ///< mean matter density of the top-level box
  double parent_dt = 0;         ///< the parent's (largest) step
  double parent_softening = 0;  ///< the parent's softening length
  double source_shell = 0;      ///< width of the near-source shell (0: none, the paper)
  std::string parent_config;    ///< the parent's configuration (YAML text)
  std::string code_version;     ///< version of the code that wrote it
  Units units;                  ///< unit system
};

/// One recorded parent step: the state at `time`, after the parent's force computation there.
struct BoundaryStep {
  std::uint64_t step = 0;  ///< parent step count (0: the initial state)
  double time = 0;         ///< parent time (cosmic time in comoving runs)
  /// Gravitational acceleration of everything outside the region except the near sources
  /// (periodic images and, in a child, its own recorded field included) at the grid nodes; the
  /// child adds its own self-gravity and that of the near sources. Node (i, j, k) (x slowest) holds
  /// 3 floats at 3 (i G^2 + j G + k).
  std::vector<float> tidal;
  /// Particles that entered the region since the previous record, with their accelerations
  /// (gravity in ax/ay/az, SPH in hax/hay/haz and dudt) at `time`.
  Particles inflow;
  /// SPH gradients of the inflow particles: 6 per particle, grad rho then grad u (gas only).
  std::vector<double> inflow_grad;
  /// Gas particles outside the region within their kernel support of it (SPH ghosts).
  Particles ghosts;
  /// SPH gradients of the ghosts: 6 per ghost, grad rho then grad u.
  std::vector<double> ghost_grad;
  /// Near sources: every particle outside the region within source_shell of it. Their gravity is
  /// not in `tidal`; the child computes it directly (replay.source_softening, split by refine), so
  /// that the grid holds only a field that is smooth on the grid's scale.
  Particles sources;
};

/// File name of the boundary file whose first step is `first_step`.
std::string boundary_file_name(std::uint64_t first_step);

/// Writes the steps (consecutive, at least one) into `file` (FILE.tmp, then rename), datasets
/// chunked and compressed. Throws RunError.
void write_boundary_file(const std::filesystem::path& file, const BoundaryHeader& h,
                         std::span<const BoundaryStep> steps);

/// Reads the header and the step times of a boundary file. Throws InputError naming the file and
/// the attribute or dataset when it is not a valid boundary file.
BoundaryHeader read_boundary_header(const std::filesystem::path& file,
                                    std::vector<std::uint64_t>* steps = nullptr,
                                    std::vector<double>* times = nullptr);

/// Reads every step of a boundary file. Throws InputError naming file and dataset.
std::vector<BoundaryStep> read_boundary_steps(const std::filesystem::path& file);

/// The boundary files in `dir`, sorted by first step (empty when there are none).
std::vector<std::filesystem::path> list_boundary_files(const std::filesystem::path& dir);

}  // namespace multizoom::io
