#pragma once
// Private to the run library: the run driver. It owns the particles, the integrator's state and
// the list of modules, and calls them in the operator-split order of docs/step.md. Each member
// function is one stage of a run; none knows a particular module.
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/core/ids.hpp"
#include "multizoom/core/output_lock.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/cosmology/background.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/io/snapshot.hpp"
#include "multizoom/module/module.hpp"
#include "multizoom/run/run_config.hpp"
#include "multizoom/run/stepping.hpp"
#include "multizoom/run/timeline.hpp"
#include "multizoom/sph/hydro.hpp"

namespace multizoom::run {

// How the forces see the half-step velocities and energies predicted to the time of the forces
// (h = 0: no prediction), and the scale factor there. Outside comoving runs the three factors are
// one h / 2; in comoving runs they are the second half step's kick, hydro kick and energy
// (int dt / a^2) factors (docs/cosmology.md).
struct Prediction {
  double h = 0.0;       // gravity (and, outside comoving runs, every) factor
  double hydro = 0.0;   // hydro kick factor (comoving runs)
  double energy = 0.0;  // entropic-energy factor (comoving runs)
  double a = 1.0;       // scale factor at the force time (comoving runs)
};

// The kick, drift and prediction factors of one step from t0 to t1.
struct StepFactors {
  double k0 = 0, dr = 0, k1 = 0;  // gravity kicks and drift
  double hk0 = 0, hk1 = 0;        // hydro kicks
  double e0 = 0, e1 = 0;          // energy (entropic-energy) half steps
  Prediction pred;                // the forces' prediction at t1
  module::Interval interval;      // what the modules see
};

class Driver {
 public:
  Driver(const RunConfig& c, const std::optional<std::filesystem::path>& restart,
         bool output_locked);
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;
  // Steps to time.end; returns the number of steps taken.
  long long run();

 private:
  // Set-up (driver.cpp).
  void load(const std::optional<std::filesystem::path>& restart);
  void setup_physics();
  void create_outputs(bool output_locked);
  void start_modules();
  void start_fresh();
  void announce() const;
  // One step (step.cpp).
  StepFactors factors(double t0, double t1) const;
  void step(double t_next);
  void compute_forces(const Prediction& pred);
  void hydro_forces(const Prediction& pred);
  void reduce_step_limits();
  template <class Verb>
  void each_module(const char* phase, Verb&& verb);
  // Outputs (outputs.cpp).
  void record(double dt_used);
  void write_due_snapshots();
  void write_snapshot(std::size_t i);
  void checkpoint();
  io::WriteInfo write_info(double time) const;
  RunError named_failure(const RunError& e) const;
  void check_finite();

  const RunConfig& c_;
  const double wall0_;
  const int threads_;
  PhaseTimers timers_;
  Particles p_;
  Particles ghosts_;  // SPH ghosts: neighbours only, drifting at their velocity (ghosts.file, zoom)
  io::RunState state_;
  bool restarted_ = false;
  std::array<double, 3> box_{};
  std::optional<cosmology::Background> bg_;  // comoving integration (velocities hold p = a^2 v)
  std::unique_ptr<gravity::Solver> solver_;
  module::Frame frame_;
  IdAllocator ids_;
  std::unique_ptr<module::World> world_;
  module::ModuleList modules_;
  std::optional<OutputLock> lock_;
  std::optional<TimeGrid> grid_;
  std::unique_ptr<Timeline> timeline_;
  std::vector<std::string> columns_;  // the modules' timeline columns
  // Integrator state.
  bool hydro_ = false;            // SPH on: hydro.enabled and gas particles present
  bool have_forces_ = false;      // accelerations of a previous computation are in the particles
  bool adaptive_ = false;         // steps from the limits (time.courant > 0)
  double force_time_ = 0;         // the time of the next force computation
  double step_limit_ = INFINITY;  // adaptive step limit of the last force computation
  std::size_t hydro_unconverged_ = 0;  // smoothing lengths left at max_iterations, all steps
  sph::HydroWorkspace hydro_ws_;
  std::vector<std::size_t> sph_members_;      // the SPH active set
  std::vector<double> pvx_, pvy_, pvz_, pu_;  // the predicted state the SPH loops read
  std::vector<double> h_over_vsig_, dt_max_;  // per-particle step limits
  // Diagnostics and outputs.
  std::filesystem::path last_ckpt_;  // newest complete checkpoint (named in errors)
  double e_clamp_ = 0;               // thermal energy created by clamping u at zero
  bool conservative_ = false;        // energy conservation is checked (diagnostics.energy_warning)
  double e_ref_ = NAN, e_scale_ = NAN;
  bool energy_warned_ = false;
  double wall_offset_ = 0;
};

// Calls verb(module) for every module in registry order, timed as the phase "<name> <phase>".
template <class Verb>
void Driver::each_module(const char* phase, Verb&& verb) {
  for (auto& m : modules_) {
    ScopedPhase t(timers_, m->name() + " " + phase);
    verb(*m);
  }
}

// Stage functions shared by the driver's files (run.cpp, step.cpp, checks.cpp).
Particles load_ghosts(const RunConfig& c, const std::array<double, 3>& box);
double kick(Particles& p, double h, double hk, double he, bool hydro);
void drift(Particles& p, double h, const std::array<double, 3>& box, bool periodic);
std::string describe_checkpoint(const std::filesystem::path& last_ckpt);
void check_finite(const Particles& p, bool hydro, std::uint64_t step, double time,
                  const std::filesystem::path& last_ckpt);
double adaptive_stop(const TimeGrid& grid, double t, double limit, const RunConfig& c);
void prune_checkpoints(const std::filesystem::path& dir, std::int64_t keep);
void set_counter(io::RunState& s, const std::string& name, double v);
double get_counter(const io::RunState& s, const std::string& name, double dflt);

}  // namespace multizoom::run
