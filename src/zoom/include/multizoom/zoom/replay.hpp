#pragma once
/// Replaying a recording in a child run confined to the zoom region (paper section 2.2.1): the
/// recorded tidal field interpolated by cloud-in-cell in space (and linearly in time, or held
/// from the latest record as in the paper), the inflow split to the child's mass resolution and
/// inserted at the record times, the ghosts split likewise and replaced at every record, and the
/// particles that leave the region removed.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/io/boundary.hpp"
#include "multizoom/zoom/params.hpp"
#include "multizoom/zoom/region.hpp"
#include "multizoom/zoom/split.hpp"

namespace multizoom::zoom {

/// Totals of what crossed the region's boundary.
struct FlowTotals {
  double in_n = 0, in_mass = 0;    ///< particles (after splitting) and mass inserted
  double out_n = 0, out_mass = 0;  ///< particles and mass removed
};

/// A recording opened for replay.
class Replay {
 public:
  /// Opens the boundary files of `prm.dir`; `gp` (the child's gravity; its softening replaced by
  /// the parent's with replay.source_softening: parent) computes the near sources' gravity and G
  /// sizes the inflow dispersion. Throws
  /// InputError naming the folder or file when there is no valid, consistent recording.
  Replay(const ReplayParams& prm, const gravity::Params& gp);
  ~Replay();
  /// The drift factor between two times, for the near sources' positions between records: t1 - t0
  /// (the default) or, in comoving runs where velocities are momenta a^2 dx/dt, int dt / a^2.
  void set_drift(std::function<double(double t0, double t1)> drift) { drift_ = std::move(drift); }
  /// The recording's header (region, grid, parent box).
  const io::BoundaryHeader& header() const { return header_; }
  /// The region.
  const Region& region() const { return region_; }
  /// Times of the records, increasing.
  const std::vector<double>& times() const { return times_; }
  /// Index of the record at time t (within tol), if any.
  std::optional<std::size_t> record_at(double t, double tol) const;
  /// Adds the tidal acceleration at time t to (ax, ay, az) at the n points. Throws RunError when
  /// t lies outside the recorded times.
  void add_tidal(double t, const double* x, const double* y, const double* z, std::size_t n,
                 double* ax, double* ay, double* az);
  /// Adds the tidal field and the near sources' gravity at time t (the whole field of the matter
  /// outside the region) to (ax, ay, az) at the n points.
  void add_external(double t, const double* x, const double* y, const double* z, std::size_t n,
                    double* ax, double* ay, double* az);
  /// The ghosts of record k split to the child's resolution, without the children that fall inside
  /// the region.
  Particles ghosts(std::size_t k);
  /// The inflow of record k, split to the child's resolution and moved inside the region; new IDs
  /// from next_id (the run's allocator), counted in the totals.
  Particles inflow(std::size_t k, std::uint64_t& next_id, FlowTotals& totals);
  /// Whether particle i of p leaves the region: outside it, gas only once beyond outflow_margin
  /// times its H (all at the face with at_face: the initial cut); counted in the totals.
  bool leaves(const Particles& p, std::size_t i, FlowTotals& totals, bool at_face) const;

 private:
  const io::BoundaryStep& step(std::size_t k);
  const Particles& sources(std::size_t k);  // record k's near sources, split when asked
  ReplayParams prm_;
  std::function<double(double, double)> drift_;  // empty: t1 - t0
  SplitParams split_;
  io::BoundaryHeader header_;
  Region region_;
  std::vector<double> times_;
  std::vector<std::size_t> file_of_;   // record -> file
  std::vector<std::size_t> index_in_;  // record -> index in its file
  std::vector<std::filesystem::path> files_;
  std::map<std::size_t, std::vector<io::BoundaryStep>> cache_;  // loaded files (at most 3)
  std::vector<std::size_t> cache_order_;
  std::unique_ptr<gravity::Solver> near_solver_;  // the child's (or parent's) softening
  Particles split_src_;                           // near sources of record split_k_
  std::size_t split_k_ = static_cast<std::size_t>(-1);
  std::array<double, 3> box_{};                           // periodic box (0: isolated)
  std::vector<double> sx_, sy_, sz_, bx_, by_, bz_, bp_;  // scratch of the near sources
};

}  // namespace multizoom::zoom
