// The run driver's set-up and loop: load, physics, outputs, modules, then the steps.
#include "driver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "multizoom/core/error.hpp"
#include "multizoom/core/morton.hpp"
#include "multizoom/octree/octree.hpp"
#include "multizoom/run/progress.hpp"
#include "multizoom/run/registry.hpp"
#include "multizoom/run/run.hpp"
#include "variables.hpp"

namespace multizoom::run {

Driver::Driver(const RunConfig& c, const std::optional<std::filesystem::path>& restart,
               bool output_locked)
    : c_(c), wall0_(wall_seconds()), threads_(omp_get_max_threads()) {
  load(restart);
  setup_physics();
  create_outputs(output_locked);
  start_modules();
  grid_.emplace(TimeGrid{c.t_begin, c.dt, c.t_end, c.out_times});
  announce();
  if (!restarted_) start_fresh();
  timeline_ = std::make_unique<Timeline>(
      c.out_dir / "timeline.csv", restarted_ ? static_cast<long long>(state_.step) : -1, columns_);
}

Driver::~Driver() = default;

// The particles, ghosts and state: from the ICs (and ghosts.file), or from a checkpoint.
void Driver::load(const std::optional<std::filesystem::path>& restart) {
  ScopedPhase t(timers_, "read input");
  if (restart) {
    p_ = io::read_checkpoint(*restart, state_, &ghosts_);
    step_limit_ = state_.step_limit;
    restarted_ = true;
    // The box and validation come from the ICs' header unless box.size is set.
    box_ = c_.box ? *c_.box : std::array<double, 3>{0, 0, 0};
    if (!c_.box && c_.periodic) load_initial_conditions(c_, box_);
    have_forces_ = true;  // the checkpoint carries the accelerations of its last step
    if (state_.threads != threads_)
      std::fprintf(stderr,
                   "warning: checkpoint written with %lld threads, restarting with %d: results "
                   "will not be bit-for-bit identical to an unbroken run\n",
                   static_cast<long long>(state_.threads), threads_);
    ids_.set_next(state_.next_id);
    last_ckpt_ = *restart;
  } else {
    p_ = load_initial_conditions(c_, box_);
    ghosts_ = load_ghosts(c_, box_);
    state_.time = c_.t_begin;
  }
}

// SPH on or off, the comoving background (and the ICs' conversion to the integration
// variables), the gravity solver and the modules' frame.
void Driver::setup_physics() {
  hydro_ = c_.hydro.enabled && std::any_of(p_.type.begin(), p_.type.end(), [](std::uint8_t t) {
             return t == static_cast<std::uint8_t>(Species::Gas);
           });
  if (c_.cosmology.enabled) {
    if (hydro_ && c_.hydro.forces.balsara)
      throw InputError(
          fmt::format("{}: hydro.balsara: the Balsara switch is not available in comoving "
                      "runs (cosmology.enabled) yet",
                      c_.origin));
    bg_.emplace(c_.cosmology.densities);
    if (!restarted_)
      for (Particles* set : {&p_, &ghosts_})
        to_integration_variables(*set, c_.cosmology.a_begin(), c_.hydro.forces.gamma, hydro_);
  }
  gravity::Params gp = c_.gravity;
  if (c_.periodic) gp.box = box_[0];
  {
    ScopedPhase t(timers_, "gravity setup");
    solver_ = gravity::make_solver(gp);
  }
  frame_.origin = c_.origin;
  frame_.out_dir = c_.out_dir;
  frame_.ics_file = c_.ics_file;
  frame_.box = box_;
  frame_.periodic = c_.periodic;
  frame_.units = c_.units;
  frame_.t_begin = c_.t_begin;
  frame_.t_end = c_.t_end;
  frame_.dt = c_.dt;
  frame_.background = bg_ ? &*bg_ : nullptr;
  frame_.a_begin = c_.cosmology.enabled ? c_.cosmology.a_begin() : 1.0;
  frame_.hydro = hydro_;
  frame_.hydro_configured = c_.hydro.enabled;
  frame_.kernel = c_.hydro.density.kernel;
  frame_.density = c_.hydro.density;
  frame_.gamma = c_.hydro.forces.gamma;
  frame_.gravity = gp;
  frame_.solver = solver_.get();
}

// Everything validated: the output folder, its lock and used_parameters.yaml.
void Driver::create_outputs(bool output_locked) {
  std::error_code ec;
  std::filesystem::create_directories(c_.out_dir / "checkpoints", ec);
  if (ec)
    throw RunError(
        fmt::format("{}: cannot create output folder: {}", c_.out_dir.string(), ec.message()));
  // One run per output folder: taken before anything is written into it.
  if (!output_locked) lock_.emplace(c_.out_dir);
  e_clamp_ = get_counter(state_, "energy_clamped", 0.0);
  e_ref_ = get_counter(state_, "energy_reference", NAN);
  e_scale_ = get_counter(state_, "energy_scale", NAN);
  config::write_yaml(c_.used, c_.out_dir / "used_parameters.yaml");
  YAML::Emitter em;
  em << c_.used;
  state_.config_yaml = em.c_str();
  state_.threads = threads_;
  frame_.config_yaml = state_.config_yaml;
}

// The registry's enabled modules, started (fresh) or resumed from their checkpoint groups; the
// ID allocator seeded above every ID left after their start.
void Driver::start_modules() {
  world_ = std::make_unique<module::World>(p_, ghosts_, ids_, frame_);
  world_->set_clock(state_.step, state_.time);
  {
    ScopedPhase t(timers_, "modules setup");
    modules_ = make_modules(c_.used, frame_, p_);
  }
  for (auto& m : modules_) {
    ScopedPhase t(timers_, m->name() + " setup");
    if (restarted_) {
      module::State s;
      s.module = m->name();
      for (const auto& saved : state_.modules)
        if (saved.module == s.module) s = saved;
      try {
        m->resume(*world_, s);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", last_ckpt_.string(), e.what()));
      }
    } else {
      m->start(*world_, state_.time);
    }
    if (m->limits_steps() && (bg_ || c_.replay.enabled))
      throw InputError(fmt::format(
          "{}: {}: a module that limits the step needs adaptive steps, which are not available "
          "in comoving runs or with replay yet",
          c_.origin, m->name()));
    adaptive_ = adaptive_ || m->limits_steps();
    for (auto& col : m->columns()) columns_.push_back(col);
  }
  // New IDs above every ID present (after a restart too: a checkpoint of a version before the
  // allocator holds no next ID).
  ids_.reserve_above(p_);
  adaptive_ = adaptive_ || c_.courant > 0;
  // Energy conservation is checked in runs without energy sources other than the modules'
  // budgets (no comoving integration, ghosts, or a module open to the outside: the replay).
  conservative_ =
      !bg_ && ghosts_.size() == 0 && c_.energy_warning > 0 &&
      std::all_of(modules_.begin(), modules_.end(), [](const auto& m) { return m->closed(); });
}

void Driver::announce() const {
  std::size_t later = 0;
  for (double t : c_.out_times)
    if (t > c_.t_end + grid_->tol()) ++later;
  if (later > 0)
    std::fprintf(stderr,
                 "note: %zu output time(s) after time.end = %g are not written by this run (a "
                 "restart with a later time.end writes them)\n",
                 later, c_.t_end);
  std::fprintf(
      stderr,
      "multizoom run: %zu particles, %s gravity (%s), %d threads, t = %g -> %g, dt = %g%s%s\n",
      p_.size(), solver_->name().c_str(), c_.units.describe().c_str(), threads_, state_.time,
      c_.t_end, c_.dt,
      c_.courant > 0 ? fmt::format(" at most, Courant {}", c_.courant).c_str() : "",
      restarted_ ? " (restarted)" : "");
  if (ghosts_.size() > 0)
    std::fprintf(stderr, "multizoom run: %zu SPH ghost particles from %s\n", ghosts_.size(),
                 c_.ghosts_file.string().c_str());
  for (const auto& m : modules_)
    std::fprintf(stderr, "multizoom run: module %s\n", m->name().c_str());
}

// A fresh run: Morton order, the first forces, their check, the modules' initial record.
void Driver::start_fresh() {
  // Morton order in memory: the hook the tree builds on (deterministic stable sort).
  std::array<double, 3> lo{};
  double size = 0;
  if (c_.periodic) {
    lo = {0, 0, 0};
    size = std::max({box_[0], box_[1], box_[2]});
  } else {
    bounding_cube(p_.x.data(), p_.y.data(), p_.z.data(), p_.size(), lo, size);
  }
  morton_reorder(p_, lo, size);
  force_time_ = state_.time;
  Prediction start;
  if (bg_) start.a = c_.cosmology.a_begin();
  compute_forces(start);
  check_finite();
  each_module("step", [&](module::Module& m) { m.after_initial_forces(*world_, state_.time); });
}

long long Driver::run() {
  wall_offset_ = state_.wall_s;
  if (!restarted_) {
    record(0.0);
    state_.next_output = 0;
    write_due_snapshots();
  } else {
    state_.next_output = grid_->next_output(state_.time);
  }
  Progress progress(grid_->steps_left(state_.time), [this] {
    std::string s;
    for (const auto& m : modules_) {
      const std::string e = m->progress(p_);
      if (e.empty()) continue;
      if (!s.empty()) s += "  ";
      s += e;
    }
    return s;
  });
  long long steps = 0;
  double last_ckpt_wall = wall_seconds();
  // A failure inside a step (a force solver's error, a lost write of the recorder) names the
  // step and the last good checkpoint, as the output writes do.
  try {
    while (!grid_->finished(state_.time)) {
      const double t0 = state_.time;
      const double t_next =
          adaptive_ ? adaptive_stop(*grid_, t0, step_limit_, c_) : grid_->next_stop(t0);
      step(t_next);
      ++steps;
      const bool due = grid_->output_due(state_.next_output, state_.time);
      if (due || state_.step % static_cast<std::uint64_t>(c_.timeline_every) == 0 ||
          grid_->finished(state_.time))
        record(t_next - t0);
      write_due_snapshots();
      const bool step_ckpt = c_.checkpoint_every > 0 &&
                             state_.step % static_cast<std::uint64_t>(c_.checkpoint_every) == 0;
      const bool wall_ckpt =
          c_.checkpoint_seconds > 0 && wall_seconds() - last_ckpt_wall >= c_.checkpoint_seconds;
      if ((step_ckpt || wall_ckpt) && !grid_->finished(state_.time)) {
        checkpoint();
        last_ckpt_wall = wall_seconds();
      }
      progress.update(state_.step, state_.time);
    }
  } catch (const RunError& e) {
    if (std::string(e.what()).find("last good checkpoint") != std::string::npos) throw;
    throw RunError(fmt::format("{}\n  (in step {} from time {}); the last good checkpoint is {}",
                               e.what(), state_.step + 1, state_.time,
                               describe_checkpoint(last_ckpt_)));
  }
  checkpoint();
  timeline_->flush();
  progress.finish(state_.step, state_.time);
  each_module("finish", [&](module::Module& m) { m.finish(*world_); });
  if (hydro_unconverged_ > 0)
    std::fprintf(stderr,
                 "warning: %zu smoothing-length iterations stopped at hydro.max_iterations\n",
                 hydro_unconverged_);
  const double total = wall_seconds() - wall0_;
  std::fprintf(stderr, "%s", timers_.table(total).c_str());
  return steps;
}

}  // namespace multizoom::run
