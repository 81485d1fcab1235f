// The run's checks (non-finite states), the adaptive step's end, and the checkpoint housekeeping.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "driver.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"

namespace multizoom::run {

namespace {

// The first particle (lowest index) with a non-finite position, velocity, acceleration or (gas)
// internal energy, and the field; nullopt when all are finite. One pass, cheap beside the forces.
std::optional<std::pair<std::size_t, const char*>> first_non_finite(const Particles& p,
                                                                    bool hydro) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  std::ptrdiff_t first = n;
#pragma omp parallel for schedule(static) reduction(min : first) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    // Each field times zero is 0 when finite, NaN otherwise (inf * 0 = NaN): the sum is 0 exactly
    // when every field is finite.
    double z = 0.0 * p.x[i] + 0.0 * p.y[i] + 0.0 * p.z[i] + 0.0 * p.vx[i] + 0.0 * p.vy[i] +
               0.0 * p.vz[i] + 0.0 * p.ax[i] + 0.0 * p.ay[i] + 0.0 * p.az[i];
    if (hydro) z += 0.0 * p.u[i] + 0.0 * p.hax[i] + 0.0 * p.hay[i] + 0.0 * p.haz[i];
    if (z != 0.0 && i < first) first = i;
  }
  if (first == n) return std::nullopt;
  const std::size_t i = static_cast<std::size_t>(first);
  const std::pair<const char*, double> fields[] = {
      {"position x", p.x[i]},           {"position y", p.y[i]},
      {"position z", p.z[i]},           {"velocity x", p.vx[i]},
      {"velocity y", p.vy[i]},          {"velocity z", p.vz[i]},
      {"acceleration x", p.ax[i]},      {"acceleration y", p.ay[i]},
      {"acceleration z", p.az[i]},      {"internal energy", p.u[i]},
      {"SPH acceleration x", p.hax[i]}, {"SPH acceleration y", p.hay[i]},
      {"SPH acceleration z", p.haz[i]}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) return std::make_pair(i, name);
  return std::make_pair(i, "a field");
}

}  // namespace

// The last good checkpoint as the error messages name it.
std::string describe_checkpoint(const std::filesystem::path& last_ckpt) {
  return last_ckpt.empty() ? std::string("none (none written yet)") : last_ckpt.string();
}

// Stops the run (RunError) when a particle's state is not finite, naming the step, the particle
// and the field; nothing non-finite is then ever written.
void check_finite(const Particles& p, bool hydro, std::uint64_t step, double time,
                  const std::filesystem::path& last_ckpt) {
  const auto bad = first_non_finite(p, hydro);
  if (!bad) return;
  const std::size_t i = bad->first;
  throw RunError(fmt::format(
      "step {} (time {}): particle ID {} (type {}) has a non-finite {} ({}, {}, {} / {}, {}, {}); "
      "the run is unstable (time step too long, zero softening of coincident particles, or "
      "overflowing values). Nothing non-finite was written; the last good checkpoint is {}",
      step, time, p.id[i], p.type[i], bad->second, p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i],
      p.vz[i], describe_checkpoint(last_ckpt)));
}

// The end of an adaptive step from t: t + min(dt, limit), but not beyond the next output or the
// end; a step that would stop within a millionth of a step before that target goes to it.
double adaptive_stop(const TimeGrid& grid, double t, double limit, const RunConfig& c) {
  const double h = std::min(c.dt, limit);
  if (!(h >= c.dt_min) || !(h > 0))
    throw RunError(
        fmt::format("time {}: the adaptive step {} fell below time.dt_min = {} (the "
                    "smallest per-particle limit: time.courant times H / v_sig, or a module's)",
                    t, h, c.dt_min));
  double target = grid.end;
  const std::size_t i = grid.next_output(t);
  if (i < grid.outputs.size()) target = std::min(target, grid.outputs[i]);
  return t + h >= target - 1e-6 * h ? target : t + h;
}

void prune_checkpoints(const std::filesystem::path& dir, std::int64_t keep) {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const auto name = e.path().filename().string();
    if (name.starts_with("checkpoint_") && name.ends_with(".hdf5")) found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep) < found.size(); ++i)
    std::filesystem::remove(found[i], ec);
}

// Sets (or adds) a named counter of the checkpoint state.
void set_counter(io::RunState& s, const std::string& name, double v) {
  for (auto& [k, x] : s.counters)
    if (k == name) {
      x = v;
      return;
    }
  s.counters.emplace_back(name, v);
}

// A named counter of a checkpoint state, or `dflt` when the checkpoint has none.
double get_counter(const io::RunState& s, const std::string& name, double dflt) {
  for (const auto& [k, x] : s.counters)
    if (k == name) return x;
  return dflt;
}

}  // namespace multizoom::run
