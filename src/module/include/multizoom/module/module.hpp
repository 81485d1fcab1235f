#pragma once
/// The module seam: what every model outside the integrator (the zoom's record and replay, and
/// next cooling, sticky particles, star formation, feedback, mass loss, groups on the fly)
/// implements. The driver builds the list of enabled modules once, from the validated
/// configuration (src/run/registry.cpp), and calls their verbs in the operator-split order of
/// docs/step.md. Every verb acts on whole particle sets (one virtual call per step, never per
/// particle), and every default does nothing, so a module overrides only what it needs.
/// src/none/ is the template to copy.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "multizoom/core/fields.hpp"
#include "multizoom/core/ids.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/module/frame.hpp"
#include "multizoom/module/neighbours.hpp"
#include "multizoom/module/state.hpp"

namespace multizoom::module {

/// The particles a module may change, with the one path by which particles are added, removed
/// or change type (so that the driver knows the set changed, and IDs come from one allocator).
class World {
 public:
  /// A world over the run's particles, SPH ghosts and ID allocator.
  World(Particles& p, Particles& ghosts, IdAllocator& ids, const Frame& frame)
      : p_(p), ghosts_(ghosts), ids_(ids), frame_(frame), neighbours_(frame) {}
  /// The evolved particles (state at the current time).
  Particles& particles() { return p_; }
  /// The evolved particles, read-only.
  const Particles& particles() const { return p_; }
  /// SPH ghosts: neighbours in the SPH sums that are not evolved (they drift at their velocity).
  Particles& ghosts() { return ghosts_; }
  /// The run's frame.
  const Frame& frame() const { return frame_; }
  /// The one allocator of new particle IDs.
  IdAllocator& ids() { return ids_; }
  /// Appends `add` (IDs already taken from ids()). Returns the number added.
  std::size_t add(const Particles& add);
  /// Removes the particles i for which drop(i) holds (asked in increasing i); returns how many.
  template <class Drop>
  std::size_t remove_if(Drop&& drop) {
    const std::size_t n = keep_if(p_, [&](std::size_t i) { return !drop(i); });
    if (n) changed();
    return n;
  }
  /// Particle i becomes of type t (gas turning into a star); fields the new type does not carry
  /// are zeroed.
  void change_type(std::size_t i, std::uint8_t t);
  /// Counts every add, remove and type change (for a driver that re-sorts or rebuilds on a
  /// change: today the trees are rebuilt every step anyway).
  std::uint64_t changes() const { return changes_; }
  /// Neighbour searches over particle sets, built at most once per set and step (and again after
  /// any add, remove or type change). A set's name stands for one selection rule.
  Neighbours& neighbours() { return neighbours_; }
  /// Steps completed and the current time (set by the driver).
  std::uint64_t step() const { return step_; }
  /// The current time.
  double time() const { return time_; }
  /// Sets the clock at the start of a run and after each step (neighbour indices expire).
  void set_clock(std::uint64_t step, double time) {
    step_ = step;
    time_ = time;
    neighbours_.clear();
  }

 private:
  Particles& p_;
  Particles& ghosts_;
  IdAllocator& ids_;
  const Frame& frame_;
  // Counts a change of the set; neighbour indices over the old rows expire.
  void changed() {
    ++changes_;
    neighbours_.clear();
  }
  Neighbours neighbours_;
  std::uint64_t changes_ = 0;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
};

/// Points where a module adds accelerations (structure of arrays; accumulated, never
/// overwritten): the run's particles, or the nodes of a recorded tidal grid.
struct Targets {
  const double* x = nullptr;  ///< positions
  const double* y = nullptr;  ///< positions
  const double* z = nullptr;  ///< positions
  double* ax = nullptr;       ///< accelerations (added to)
  double* ay = nullptr;       ///< accelerations (added to)
  double* az = nullptr;       ///< accelerations (added to)
  std::size_t n = 0;          ///< count
};

/// One step, as the verbs see it.
struct Interval {
  std::uint64_t step = 0;  ///< the step's number (completed steps after it)
  double t0 = 0.0;         ///< start time
  double t1 = 0.0;         ///< end time
  double a0 = 1.0;         ///< scale factor at t0 (comoving runs; 1 otherwise)
  double a1 = 1.0;         ///< scale factor at t1 (comoving runs; 1 otherwise)
  /// The drift factor of the step: positions moved by drift * v (t1 - t0 outside comoving runs;
  /// the integral of dt / a^2 with the momenta as velocities in comoving runs).
  double drift = 0.0;
};

/// Parameters a module writes into every snapshot's /Parameters group.
struct Parameters {
  std::vector<std::pair<std::string, double>> numbers;       ///< numeric parameters
  std::vector<std::pair<std::string, std::string>> strings;  ///< text parameters
  /// Snapshot datasets written even where every value is zero (Metallicity, Temperature of a
  /// multiphase run: the files then have the same layout at every output).
  std::vector<std::string> datasets;
};

/// A run-time module. Verbs are listed in the order the driver calls them (docs/step.md).
class Module {
 public:
  virtual ~Module() = default;
  /// Short name: the checkpoint group, log lines and timer phases.
  virtual std::string name() const = 0;

  /// Fresh run, after the ICs are loaded, before the first force computation.
  virtual void start(World& /*w*/, double /*t*/) {}
  /// Restart from a checkpoint: `s` is what save() stored (empty entries when none).
  virtual void resume(World& /*w*/, const State& /*s*/) {}
  /// After each drift of the step `iv`, before the forces (particles that left a region go
  /// here; the velocities are still those the drift used).
  virtual void after_drift(World& /*w*/, const Interval& /*iv*/) {}
  /// Narrows the SPH members (indices into the particles, increasing; all gas by default): the
  /// multiphase model takes cold gas out.
  virtual void select_sph(const Particles& /*p*/, std::vector<std::size_t>& /*members*/) const {}
  /// Adds accelerations at time t on the targets (after gravity, before SPH: gravitational-like
  /// forces; the replayed tidal field, an external potential).
  virtual void add_forces(double /*t*/, const Targets& /*tg*/) {}
  /// True when the module limits the step (limit_steps): the run then takes adaptive steps
  /// min(time.dt, the smallest limit) even without time.courant.
  virtual bool limits_steps() const { return false; }
  /// Lowers the per-particle step limits `dt_max` (size: the particles) after the forces.
  virtual void limit_steps(const Particles& /*p*/, std::span<double> /*dt_max*/) {}
  /// The net energy it has added to the system so far (feedback minus cooling losses, ...; in
  /// the run's variables): the energy check watches E_total minus the sum of these.
  virtual double energy_added(const Particles& /*p*/) const { return 0.0; }
  /// False when the module exchanges mass or energy with the outside in ways energy_added()
  /// does not count (the replay's inflow and outflow): the energy check is then off.
  virtual bool closed() const { return true; }
  /// Source terms over the whole step [iv.t0, iv.t1], after its second kick (cooling, heating,
  /// star formation, feedback, mass loss, sticky collisions).
  virtual void sources(World& /*w*/, const Interval& /*iv*/) {}
  /// After a complete step (inflow inserted, boundary recorded).
  virtual void after_step(World& /*w*/, const Interval& /*iv*/) {}
  /// The initial state of a fresh run, after the first force computation (the first record).
  virtual void after_initial_forces(World& /*w*/, double /*t*/) {}
  /// At each snapshot, before it is written (groups on the fly, derived fields).
  virtual void at_output(World& /*w*/, std::size_t /*index*/, double /*t*/) {}
  /// The parameters it writes into snapshot headers.
  virtual void parameters(Parameters& /*out*/) const {}
  /// Columns it adds to timeline.csv (cumulative energy budgets, masses).
  virtual std::vector<std::string> columns() const { return {}; }
  /// The values of columns(), in the same order.
  virtual void column_values(const Particles& /*p*/, std::vector<double>& /*out*/) const {}
  /// A short text for the progress line (phase masses), empty for none.
  virtual std::string progress(const Particles& /*p*/) const { return {}; }
  /// Before each checkpoint: buffers flushed, state stored.
  virtual void save(State& /*s*/) {}
  /// At the end of the run (flush files, print a summary).
  virtual void finish(World& /*w*/) {}
};

/// The list of enabled modules of a run, in registry order.
using ModuleList = std::vector<std::unique_ptr<Module>>;

}  // namespace multizoom::module
