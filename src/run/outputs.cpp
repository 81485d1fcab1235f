// The run's outputs: timeline rows with the energy check, snapshots (in the snapshot variables),
// checkpoints (the integration variables and every module's state), each failure naming the last
// good checkpoint.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "driver.hpp"
#include "multizoom/core/error.hpp"
#include "variables.hpp"

namespace multizoom::run {

void Driver::check_finite() {
  ScopedPhase t(timers_, "checks");
  run::check_finite(p_, hydro_, state_.step, state_.time, last_ckpt_);
}

// One timeline row; comoving runs: the time column is the scale factor (the contract), the
// energies those of the comoving variables (p as velocities).
void Driver::record(double dt_used) {
  ScopedPhase t(timers_, "diagnostics");
  // Totals over every rank (the Communicator: the identity in a single-process run).
  Diagnostics d = diagnostics(p_);
  for (double* v : {&d.e_kin, &d.e_pot, &d.e_therm, &d.momentum[0], &d.momentum[1], &d.momentum[2],
                    &d.abs_momentum})
    *v = frame_.comm.sum(*v);
  const double e = d.e_total();
  if (!std::isfinite(e))
    throw RunError(fmt::format(
        "step {} (time {}): the total energy is not finite (E_kin {}, E_pot {}, E_therm {}): "
        "overflowing values; nothing non-finite was written; the last good checkpoint is {}",
        state_.step, state_.time, d.e_kin, d.e_pot, d.e_therm, describe_checkpoint(last_ckpt_)));
  if (conservative_) {
    // E_total minus what the modules added (zero without energy sources: E_total itself).
    double added = 0.0;
    for (const auto& m : modules_) added += m->energy_added(p_);
    const double budget = e - added;
    if (std::isnan(e_ref_)) {
      e_ref_ = budget;
      // |E0|, or the sum of the parts' magnitudes when they cancel (E0 near 0).
      e_scale_ = std::max(std::abs(budget), 1e-3 * (d.e_kin + std::abs(d.e_pot) + d.e_therm));
    }
    const double drift = std::abs(budget - e_ref_) / e_scale_;
    if (!energy_warned_ && e_scale_ > 0 && drift > c_.energy_warning) {
      energy_warned_ = true;
      std::fprintf(stderr,
                   "warning: step %llu (time %g): the total energy has drifted by %.3g of its "
                   "initial value (diagnostics.energy_warning = %g): the time step or the "
                   "softening may be too coarse for this system\n",
                   static_cast<unsigned long long>(state_.step), state_.time, drift,
                   c_.energy_warning);
    }
  }
  std::vector<double> extra;
  for (const auto& m : modules_) m->column_values(p_, extra);
  const double wall = wall_offset_ + wall_seconds() - wall0_;
  timeline_->row(state_.step, bg_ ? frame_.a_of(state_.time) : state_.time, dt_used, d, wall,
                 e_clamp_, extra);
}

// Output writes name the last good checkpoint when they fail (a full disk).
RunError Driver::named_failure(const RunError& e) const {
  return RunError(fmt::format(
      "{}\n  nothing was committed under the final name; the last good checkpoint is {}", e.what(),
      describe_checkpoint(last_ckpt_)));
}

// Outputs due now that have not been written yet (state_.next_output tracks them).
void Driver::write_due_snapshots() {
  try {
    std::size_t i = state_.next_output;
    while (grid_->output_due(i, state_.time)) {
      ScopedPhase t(timers_, "snapshots");
      each_module("output", [&](module::Module& m) { m.at_output(*world_, i, grid_->outputs[i]); });
      write_snapshot(i);
      ++i;
    }
    state_.next_output = i;
  } catch (const RunError& e) {
    throw named_failure(e);
  }
}

// The header carries the requested output time: the state is at the grid time within
// TimeGrid::tol() of it (a target near a grid point snaps to begin + k dt, e.g. 3 * 0.1 is
// 0.30000000000000004), and users select snapshots by the time they asked for.
void Driver::write_snapshot(std::size_t i) {
  const auto name = c_.out_dir / fmt::format("snapshot_{:04d}.hdf5", i);
  const double t = grid_->outputs[i];
  if (bg_)
    io::write_snapshot(name,
                       to_snapshot_variables(p_, frame_.a_of(t), c_.hydro.forces.gamma, hydro_),
                       write_info(t));
  else
    io::write_snapshot(name, p_, write_info(t));
}

void Driver::checkpoint() {
  ScopedPhase t(timers_, "checkpoints");
  const auto file = c_.out_dir / "checkpoints" / io::checkpoint_name(state_.step);
  try {
    timeline_->flush();
    state_.wall_s = wall_offset_ + wall_seconds() - wall0_;
    state_.step_limit = step_limit_;
    state_.next_id = ids_.next();
    state_.modules.clear();
    for (auto& m : modules_) {
      module::State s;
      s.module = m->name();
      m->save(s);
      state_.modules.push_back(std::move(s));
    }
    set_counter(state_, "energy_clamped", e_clamp_);
    if (!std::isnan(e_ref_)) {
      set_counter(state_, "energy_reference", e_ref_);
      set_counter(state_, "energy_scale", e_scale_);
    }
    io::write_checkpoint(file, p_, state_, ghosts_);
  } catch (const RunError& e) {
    throw named_failure(e);
  }
  last_ckpt_ = file;
  // Older checkpoints go only once the new one is complete and verified.
  prune_checkpoints(c_.out_dir / "checkpoints", c_.checkpoint_keep);
}

// The snapshot header: the run's own keys, gravity's and SPH's, then each module's.
io::WriteInfo Driver::write_info(double time) const {
  io::WriteInfo w;
  w.time = time;
  if (bg_) {
    const auto& cp = c_.cosmology;
    w.time = frame_.a_of(time);  // the scale factor, as GADGET writes it
    w.redshift = 1.0 / w.time - 1.0;
    w.header_numbers = {{"Omega0", cp.densities.omega_m},
                        {"OmegaLambda", cp.densities.omega_lambda},
                        {"OmegaBaryon", cp.omega_b},
                        {"HubbleParam", cp.h}};
  }
  w.box = box_;
  w.units = c_.units;
  w.numbers = {{"Softening", c_.gravity.softening},
               {"TimeStep", c_.dt},
               {"CourantFac", c_.courant},
               {"PeriodicBoundariesOn", c_.periodic ? 1.0 : 0.0},
               {"SelfGravityOn", c_.gravity.enabled ? 1.0 : 0.0},
               {"HydroOn", hydro_ ? 1.0 : 0.0},
               {"ComovingIntegrationOn", bg_ ? 1.0 : 0.0}};
  for (auto& kv : sph::header_numbers(c_.hydro)) w.numbers.push_back(kv);
  w.strings = sph::header_strings(c_.hydro);
  for (auto& kv : gravity::header_strings(c_.gravity, *solver_)) w.strings.push_back(kv);
  module::Parameters mp;
  for (const auto& m : modules_) m->parameters(mp);
  for (auto& kv : mp.numbers) w.numbers.push_back(kv);
  for (auto& kv : mp.strings) w.strings.push_back(kv);
  w.always = mp.datasets;
  return w;
}

}  // namespace multizoom::run
