#pragma once
/// What a module may know of its run: the read-only frame (box, units, times, cosmology, the SPH
/// and gravity settings other modules depend on) and the services it may call (the gravity solver,
/// neighbour searches, reductions over ranks). Modules never see RunConfig: each reads its own
/// sections of the validated tree and gets this frame.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "multizoom/core/units.hpp"
#include "multizoom/cosmology/background.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/sph/density.hpp"
#include "multizoom/sph/kernel.hpp"

namespace multizoom::module {

/// Reductions over the ranks of a run. A single-process run has one rank and every reduction is
/// the identity; every verb that sums over particles (mean densities, diagnostics, step limits)
/// reduces through it, so that domain decomposition changes only this class.
class Communicator {
 public:
  /// This process's rank.
  int rank() const { return 0; }
  /// Number of ranks.
  int size() const { return 1; }
  /// Sum over ranks.
  double sum(double v) const { return v; }
  /// Sum over ranks.
  std::uint64_t sum(std::uint64_t v) const { return v; }
  /// Minimum over ranks.
  double min(double v) const { return v; }
  /// Maximum over ranks.
  double max(double v) const { return v; }
};

/// The read-only frame of a run, set once before any module starts.
struct Frame {
  std::string origin;              ///< configuration file, for messages
  std::filesystem::path out_dir;   ///< output folder (modules write their files there)
  std::filesystem::path ics_file;  ///< initial conditions, for messages
  std::string config_yaml;         ///< the run's whole configuration (provenance records)
  std::array<double, 3> box{};     ///< box sides (zero when isolated and unknown)
  bool periodic = false;           ///< periodic box
  Units units;                     ///< unit system
  double t_begin = 0.0;            ///< time.begin
  double t_end = 0.0;              ///< time.end
  double dt = 0.0;                 ///< time.dt (the largest step)
  const cosmology::Background* background = nullptr;  ///< comoving runs (else null)
  double a_begin = 1.0;                               ///< scale factor at t_begin (comoving runs)
  bool hydro = false;             ///< SPH on in this run (hydro.enabled and gas present)
  bool hydro_configured = false;  ///< hydro.enabled (whether or not gas is present)
  sph::KernelType kernel = sph::KernelType::CubicSpline;  ///< the SPH kernel
  double gamma = 5.0 / 3.0;                               ///< adiabatic index
  sph::DensityParams density;  ///< the SPH density loop's settings (kernel, neighbour number)
  gravity::Params gravity;     ///< validated gravity section (G from the units)
  const gravity::Solver* solver = nullptr;  ///< the run's gravity solver (a service)
  Communicator comm;                        ///< reductions over ranks

  /// Throws InputError (exit 2) naming `section` unless the units are physical (all three of
  /// units.length_in_cm, mass_in_g, velocity_in_cm_per_s): the physics modules need cgs.
  void require_physical_units(const std::string& section) const;
  /// True in comoving runs.
  bool comoving() const { return background != nullptr; }
  /// Scale factor at cosmic time t (comoving runs; 1 otherwise), from a_begin without
  /// accumulation.
  double a_of(double t) const;
};

}  // namespace multizoom::module
