#pragma once
/// Recording the boundary of a zoom region in a run (paper section 2.2.1): at every step the
/// tidal field of the matter outside the region on a grid (by the run's own gravity solver, so
/// with periodic images when the box is periodic), the particles that entered the region, and the
/// SPH ghosts (gas just outside, within its kernel support) with density and energy gradients.
/// Steps are buffered and written as boundary files of `flush_steps` steps (and at checkpoints).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/io/boundary.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/kernel.hpp"
#include "multizoom/zoom/params.hpp"
#include "multizoom/zoom/region.hpp"

namespace multizoom::zoom {

/// Adds an external acceleration (e.g. the run's own replayed tidal field) at n points.
using ExternalField =
    std::function<void(double t, const double* x, const double* y, const double* z, std::size_t n,
                       double* ax, double* ay, double* az)>;

/// What one record measured.
struct RecordStats {
  std::size_t inflow = 0;  ///< particles that entered
  std::size_t ghosts = 0;  ///< ghosts recorded
};

/// Records a zoom region's boundary, step after step.
class Recorder {
 public:
  /// `header` carries the run's box, units, configuration, step and mean density; the region and
  /// grid are set here from `prm` (grid from the mean spacing of `n_particles` over the box volume,
  /// or over the region when the box is not periodic). Throws InputError when the region does not
  /// lie inside a periodic box.
  Recorder(const RecordParams& prm, io::BoundaryHeader header, std::filesystem::path dir,
           const gravity::Solver& solver, sph::KernelType kernel, const Periodicity& per,
           std::size_t n_particles);
  /// Starts a fresh recording: removes earlier boundary files in the folder; the particles inside
  /// now are not inflow.
  void start(const Particles& p);
  /// Continues after a restart at `step`: removes files of later steps (written after the
  /// checkpoint), takes the particles inside now as known.
  void resume(std::uint64_t step, const Particles& p);
  /// Records the state of `p` after the force computation at `time`; `external` (may be empty)
  /// adds the run's own external field to the tidal grid.
  RecordStats record(std::uint64_t step, double time, const Particles& p,
                     const ExternalField& external);
  /// Writes the buffered steps as one boundary file (nothing when none).
  void flush();
  /// The region.
  const Region& region() const { return region_; }
  /// Tidal nodes per side.
  int grid() const { return header_.grid; }

 private:
  void remember_inside(const Particles& p);
  RecordParams prm_;
  io::BoundaryHeader header_;
  std::filesystem::path dir_;
  const gravity::Solver& solver_;
  sph::KernelType kernel_;
  Periodicity per_;
  Region region_;
  std::vector<std::uint64_t> inside_ids_;  // sorted IDs inside at the last record
  std::vector<io::BoundaryStep> pending_;
  std::size_t pending_bytes_ = 0;     // in-memory size of pending_ (estimate)
  std::vector<double> nx_, ny_, nz_;  // grid node positions
  // Scratch of the record (kept to avoid reallocation).
  std::vector<double> sx_, sy_, sz_, sm_, ax_, ay_, az_, pot_;
};

/// Distance from (x, y, z) to the region with minimum images along the periodic axes of `per`.
double periodic_distance(const Region& r, const Periodicity& per, double x, double y, double z);
/// Distance from a point inside the region to its nearest face.
double face_distance(const Region& r, double x, double y, double z);
/// The side (m / rho)^(1/3) of particle i's own volume (dark matter: rho = mean_density).
double own_side(const Particles& p, std::size_t i, double mean_density);

}  // namespace multizoom::zoom
