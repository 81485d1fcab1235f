#include "multizoom/leapfrog/run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "multizoom/core/error.hpp"
#include "multizoom/core/morton.hpp"
#include "multizoom/core/output_lock.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/cosmology/comoving.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/io/snapshot.hpp"
#include "multizoom/leapfrog/progress.hpp"
#include "multizoom/leapfrog/stepping.hpp"
#include "multizoom/leapfrog/timeline.hpp"
#include "multizoom/octree/octree.hpp"
#include "zoom_driver.hpp"

namespace multizoom::leapfrog {

Particles load_initial_conditions(const RunConfig& c, std::array<double, 3>& box) {
  io::Snapshot snap = io::read_snapshot(c.ics_file);
  box = c.box ? *c.box : snap.info.box;
  if (c.periodic) {
    for (int d = 0; d < 3; ++d)
      if (!(box[d] > 0))
        throw InputError(
            fmt::format("{}: box.periodic is true but no box size is known (set "
                        "box.size or write /Header/BoxSize in {})",
                        c.origin, c.ics_file.string()));
    io::check_inside_box(snap.particles, box, c.ics_file.string());
    if (c.gravity.enabled && !(box[0] == box[1] && box[1] == box[2]))
      throw InputError(
          fmt::format("{}: /Header/BoxSize: periodic gravity needs a cube, got [{}, {}, "
                      "{}]",
                      c.ics_file.string(), box[0], box[1], box[2]));
  }
  if (snap.particles.size() == 0)
    throw InputError(fmt::format("{}: the file holds no particles", c.ics_file.string()));
  if (snap.info.has_units) {
    const Units& f = snap.info.units;
    const Units& r = c.units;
    auto differ = [](double a, double b) { return std::abs(a / b - 1.0) > 1e-6; };
    if (f.physical && r.physical &&
        (differ(f.length_in_cm, r.length_in_cm) || differ(f.mass_in_g, r.mass_in_g) ||
         differ(f.velocity_in_cm_per_s, r.velocity_in_cm_per_s)))
      std::fprintf(stderr,
                   "warning: %s records units (%s) that differ from the run's (%s); values are "
                   "used as they are, without conversion\n",
                   c.ics_file.c_str(), f.describe().c_str(), r.describe().c_str());
  }
  return std::move(snap.particles);
}

Particles load_ghosts(const RunConfig& c, const std::array<double, 3>& box) {
  if (c.ghosts_file.empty()) return {};
  io::Snapshot snap = io::read_snapshot(c.ghosts_file);
  Particles& g = snap.particles;
  const std::string f = c.ghosts_file.string();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.type[i] != static_cast<std::uint8_t>(Species::Gas))
      throw InputError(
          fmt::format("{}: ghosts must be gas particles (PartType0); particle {} is "
                      "of type {}",
                      f, g.id[i], g.type[i]));
    if (!(g.rho[i] > 0) || !(g.hsml[i] > 0))
      throw InputError(
          fmt::format("{}: /PartType0/Density and SmoothingLength: ghosts need both, "
                      "positive (particle {} has {} and {})",
                      f, g.id[i], g.rho[i], g.hsml[i]));
  }
  if (c.periodic) io::check_inside_box(g, box, f);
  return std::move(snap.particles);
}

namespace {

// Everything a step needs, bundled so the loop below stays readable.
struct Context {
  explicit Context(const RunConfig& cfg) : c(cfg) {}
  const RunConfig& c;
  std::array<double, 3> box{};
  std::unique_ptr<gravity::Solver> solver;
  PhaseTimers timers;
  bool have_forces = false;  // accelerations from a previous computation are in the particles
  bool hydro = false;        // SPH on: hydro.enabled and gas particles present
  std::size_t hydro_unconverged = 0;  // smoothing lengths left at max_iterations, all steps
  Particles ghosts;                   // SPH ghosts: neighbours only, drifting at their velocity
  sph::HydroWorkspace hydro_ws;       // scratch of the SPH loops
  double step_limit = INFINITY;       // adaptive step limit of the last force computation
  std::vector<double> keep_vx, keep_vy, keep_vz, keep_u;  // see compute_forces
  std::optional<cosmology::Background> bg;  // comoving integration (velocities hold p = a^2 dx/dt)
  std::unique_ptr<ZoomDriver> zoom;         // record / replay of a zoom region (null when neither)
  double force_time = 0;                    // the time of the next force computation (tidal replay)
  // The scale factor at cosmic time t (comoving runs), from a_begin without accumulation.
  double a_of(double t) const {
    return bg->advance(c.cosmology.a_begin(), std::max(0.0, t - c.t_begin));
  }
};

bool has_gas(const Particles& p) {
  for (auto t : p.type)
    if (t == static_cast<std::uint8_t>(Species::Gas)) return true;
  return false;
}

// How compute_forces predicts the half-step velocities and energies to the time of the forces
// (h = 0: no prediction), and the scale factor there (comoving runs; docs/cosmology.md). Outside
// comoving runs the three factors are one h / 2; in comoving runs they are the second half step's
// kick, hydro kick and energy (int dt / a^2) factors.
struct Prediction {
  double h = 0.0;       // gravity (and, outside comoving runs, every) factor
  double hydro = 0.0;   // hydro kick factor (comoving runs)
  double energy = 0.0;  // entropic-energy factor (comoving runs)
  double a = 1.0;       // scale factor at the force time (comoving runs)
};

// Gravity, then SPH (densities, forces, du/dt) on the gas. `pred.h` > 0: the velocities and
// energies are at the half step and SPH sees them predicted to the full step (v + h/2 a,
// u + h/2 du/dt with the previous rates), as the viscosity needs synchronous velocities.
// Comoving runs: SPH on comoving positions and densities, with the momenta p as velocities and the
// entropic energy u~ (sph::ComovingFactors at pred.a).
void compute_forces(Context& ctx, Particles& p, const Prediction& pred = {}) {
  const double h_pred = pred.h;
  {
    ScopedPhase t(ctx.timers, "gravity");
    if (ctx.c.gravity.enabled)
      gravity::compute_self_gravity(*ctx.solver, p, ctx.have_forces);
    else
      gravity::clear_gravity(p);
  }
  if (ctx.zoom) {
    ScopedPhase t(ctx.timers, "zoom replay");
    ctx.zoom->add_tidal(ctx.force_time, p);
  }
  if (ctx.hydro) {
    ScopedPhase t(ctx.timers, "hydro");
    // The half-step velocities and energies are kept aside in buffers reused every step.
    std::vector<double>&vx = ctx.keep_vx, &vy = ctx.keep_vy, &vz = ctx.keep_vz, &u = ctx.keep_u;
    if (h_pred > 0) {
      vx = p.vx;
      vy = p.vy;
      vz = p.vz;
      u = p.u;
      const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
      if (!ctx.bg) {
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
          p.vx[i] += h_pred * (p.ax[i] + p.hax[i]);
          p.vy[i] += h_pred * (p.ay[i] + p.hay[i]);
          p.vz[i] += h_pred * (p.az[i] + p.haz[i]);
          p.u[i] = std::max(0.0, p.u[i] + h_pred * p.dudt[i]);
        }
      } else {
        const double kh = pred.hydro, ke = pred.energy;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
          p.vx[i] += h_pred * p.ax[i] + kh * p.hax[i];
          p.vy[i] += h_pred * p.ay[i] + kh * p.hay[i];
          p.vz[i] += h_pred * p.az[i] + kh * p.haz[i];
          p.u[i] = std::max(0.0, p.u[i] + ke * p.dudt[i]);
        }
      }
    }
    Periodicity per;
    if (ctx.c.periodic) per.box = ctx.box;
    sph::HydroParams hp = ctx.c.hydro;
    if (ctx.bg)
      hp.forces.comoving = sph::comoving_factors(pred.a, ctx.bg->hubble(pred.a), hp.forces.gamma);
    const auto st = sph::hydro_step(p, ctx.ghosts, per, hp, ctx.hydro_ws);
    ctx.hydro_unconverged += st.density.not_converged;
    if (ctx.c.courant > 0) ctx.step_limit = ctx.c.courant * st.forces.min_H_over_vsig;
    if (h_pred > 0) {
      p.vx.swap(vx);
      p.vy.swap(vy);
      p.vz.swap(vz);
      p.u.swap(u);
    }
  }
  ctx.have_forces = true;
}

// v += h a_grav, then (hydro) v += hk a_hydro and u += he du/dt: one h for all outside comoving
// runs; in comoving runs the kick, hydro kick and entropic-energy (int dt / a^2) factors. Returns
// the energy sum m (0 - u) that clamping negative energies at zero creates (in the run's
// variables), summed per thread in a fixed order so that it is deterministic.
double kick(Particles& p, double h, double hk, double he, bool hydro) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for simd schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    p.vx[i] += h * p.ax[i];
    p.vy[i] += h * p.ay[i];
    p.vz[i] += h * p.az[i];
  }
  if (!hydro) return 0.0;
  const int nt = n > kParallelThreshold ? omp_get_max_threads() : 1;
  std::vector<double> created(static_cast<std::size_t>(nt), 0.0);
#pragma omp parallel num_threads(nt)
  {
    double mine = 0.0;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      p.vx[i] += hk * p.hax[i];
      p.vy[i] += hk * p.hay[i];
      p.vz[i] += hk * p.haz[i];
      const double u = p.u[i] + he * p.dudt[i];
      mine += u < 0 ? -p.mass[i] * u : 0.0;
      p.u[i] = u < 0 ? 0.0 : u;
    }
    created[static_cast<std::size_t>(omp_get_thread_num())] = mine;
  }
  double sum = 0.0;
  for (double c : created) sum += c;
  return sum;
}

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

void drift(Particles& p, double h, const std::array<double, 3>& box, bool periodic) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for simd schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    p.x[i] += h * p.vx[i];
    p.y[i] += h * p.vy[i];
    p.z[i] += h * p.vz[i];
  }
  if (!periodic) return;
  auto wrap = [](double v, double l) {
    v -= l * std::floor(v / l);
    return v >= l ? v - l : v;  // floor rounding can leave v == l
  };
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    p.x[i] = wrap(p.x[i], box[0]);
    p.y[i] = wrap(p.y[i], box[1]);
    p.z[i] = wrap(p.z[i], box[2]);
  }
}

io::WriteInfo write_info(const Context& ctx, double time) {
  io::WriteInfo w;
  w.time = time;
  if (ctx.bg) {
    const auto& cp = ctx.c.cosmology;
    w.time = ctx.a_of(time);  // the scale factor, as GADGET writes it
    w.redshift = 1.0 / w.time - 1.0;
    w.header_numbers = {{"Omega0", cp.densities.omega_m},
                        {"OmegaLambda", cp.densities.omega_lambda},
                        {"OmegaBaryon", cp.omega_b},
                        {"HubbleParam", cp.h}};
  }
  w.box = ctx.box;
  w.units = ctx.c.units;
  w.numbers = {{"Softening", ctx.c.gravity.softening},
               {"TimeStep", ctx.c.dt},
               {"CourantFac", ctx.c.courant},
               {"PeriodicBoundariesOn", ctx.c.periodic ? 1.0 : 0.0},
               {"SelfGravityOn", ctx.c.gravity.enabled ? 1.0 : 0.0}};
  w.numbers.emplace_back("HydroOn", ctx.hydro ? 1.0 : 0.0);
  w.numbers.emplace_back("ComovingIntegrationOn", ctx.bg ? 1.0 : 0.0);
  w.numbers.emplace_back("Gamma", ctx.c.hydro.forces.gamma);
  w.numbers.emplace_back("DesNumNgb", ctx.c.hydro.density.neighbours);
  w.numbers.emplace_back("ArtViscAlpha", ctx.c.hydro.forces.alpha);
  w.numbers.emplace_back("ArtViscBeta", ctx.c.hydro.forces.beta);
  w.strings = {{"SPHKernel", sph::kernel_name(ctx.c.hydro.density.kernel)},
               {"SmoothingLengthConvention",
                "support radius H (W = 0 beyond H); Monaghan's h = H / 2 for cubic_spline"},
               {"SofteningKernel", ctx.c.gravity.spline ? "spline" : "plummer"},
               {"GravitySolver", ctx.solver->name()}};
  return w;
}

// The end of an adaptive step from t: t + min(dt, limit), but not beyond the next output or the
// end; a step that would stop within a millionth of a step before that target goes to it.
double adaptive_stop(const TimeGrid& grid, double t, double limit, const RunConfig& c) {
  const double h = std::min(c.dt, limit);
  if (!(h >= c.dt_min) || !(h > 0))
    throw RunError(
        fmt::format("time {}: the adaptive step {} fell below time.dt_min = {} (the "
                    "smallest H / v_sig times time.courant)",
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

}  // namespace

long long run(const RunConfig& c, const std::optional<std::filesystem::path>& restart,
              bool output_locked) {
  const double wall0 = wall_seconds();
  Context ctx(c);
  const int threads = omp_get_max_threads();

  Particles p;
  io::RunState state;
  bool restarted = false;
  {
    ScopedPhase t(ctx.timers, "read input");
    if (restart) {
      p = io::read_checkpoint(*restart, state, &ctx.ghosts);
      ctx.step_limit = state.step_limit;
      restarted = true;
      // The box and validation come from the ICs' header unless box.size is set.
      ctx.box = c.box ? *c.box : std::array<double, 3>{0, 0, 0};
      if (!c.box && c.periodic) load_initial_conditions(c, ctx.box);
      ctx.have_forces = true;  // the checkpoint carries the accelerations of its last step
      if (state.threads != threads)
        std::fprintf(stderr,
                     "warning: checkpoint written with %lld threads, restarting with %d: results "
                     "will not be bit-for-bit identical to an unbroken run\n",
                     static_cast<long long>(state.threads), threads);
    } else {
      p = load_initial_conditions(c, ctx.box);
      ctx.ghosts = load_ghosts(c, ctx.box);
      state.time = c.t_begin;
    }
  }

  ctx.hydro = c.hydro.enabled && has_gas(p);
  if (c.cosmology.enabled) {
    if (ctx.hydro && c.hydro.forces.balsara)
      throw InputError(
          fmt::format("{}: hydro.balsara: the Balsara switch is not available in comoving "
                      "runs (cosmology.enabled) yet",
                      c.origin));
    ctx.bg.emplace(c.cosmology.densities);
    if (!restarted) {
      // GADGET's snapshot velocities u = sqrt(a) dx/dt to the momenta p = a^2 dx/dt = a^1.5 u;
      // with SPH, the physical internal energy u to the entropic energy u~ = a^(3 (gamma - 1)) u.
      // Ghosts from ghosts.file are in the snapshot convention too (comoving positions,
      // densities and smoothing lengths; GADGET velocities; physical u).
      const double a0 = c.cosmology.a_begin();
      const double f = std::pow(a0, 1.5);
      for (Particles* set : {&p, &ctx.ghosts}) {
        for (auto* v : {&set->vx, &set->vy, &set->vz})
          for (double& x : *v) x *= f;
        if (ctx.hydro)
          for (std::size_t i = 0; i < set->size(); ++i)
            if (set->type[i] == static_cast<std::uint8_t>(Species::Gas))
              set->u[i] = cosmology::entropic_energy(set->u[i], a0, c.hydro.forces.gamma);
      }
    }
  }
  gravity::Params gp = c.gravity;
  if (c.periodic) gp.box = ctx.box[0];
  {
    ScopedPhase t(ctx.timers, "gravity setup");
    ctx.solver = gravity::make_solver(gp);
  }

  // Everything validated: now create outputs.
  std::error_code ec;
  std::filesystem::create_directories(c.out_dir / "checkpoints", ec);
  if (ec)
    throw RunError(
        fmt::format("{}: cannot create output folder: {}", c.out_dir.string(), ec.message()));
  // One run per output folder: taken before anything is written into it.
  std::optional<OutputLock> lock;
  if (!output_locked) lock.emplace(c.out_dir);
  // The newest complete checkpoint, named when the run stops on an error.
  std::filesystem::path last_ckpt = restarted ? *restart : std::filesystem::path{};
  // Thermal energy created by clamping negative internal energies (timeline column E_clamp).
  double e_clamp = get_counter(state, "energy_clamped", 0.0);
  // Energy conservation check (runs without energy sources): the reference energy and its scale.
  const bool conservative =
      !ctx.bg && !c.replay.enabled && ctx.ghosts.size() == 0 && c.energy_warning > 0;
  double e_ref = get_counter(state, "energy_reference", NAN);
  double e_scale = get_counter(state, "energy_scale", NAN);
  bool energy_warned = false;
  config::write_yaml(c.used, c.out_dir / "used_parameters.yaml");
  YAML::Emitter em;
  em << c.used;
  state.config_yaml = em.c_str();
  state.threads = threads;
  if (c.record.enabled || c.replay.enabled) {
    ScopedPhase t(ctx.timers, "zoom setup");
    ctx.zoom = std::make_unique<ZoomDriver>(c, *ctx.solver, ctx.box, p, state.config_yaml);
    if (restarted)
      ctx.zoom->resume(p, state);
    else
      ctx.zoom->start_fresh(p, ctx.ghosts, state.time);
  }

  TimeGrid grid{c.t_begin, c.dt, c.t_end, c.out_times};
  {
    std::size_t later = 0;
    for (double t : c.out_times)
      if (t > c.t_end + grid.tol()) ++later;
    if (later > 0)
      std::fprintf(stderr,
                   "note: %zu output time(s) after time.end = %g are not written by this run (a "
                   "restart with a later time.end writes them)\n",
                   later, c.t_end);
  }
  std::fprintf(
      stderr,
      "multizoom run: %zu particles, %s gravity (%s), %d threads, t = %g -> %g, dt = %g%s%s\n",
      p.size(), ctx.solver->name().c_str(), c.units.describe().c_str(), threads, state.time,
      c.t_end, c.dt, c.courant > 0 ? fmt::format(" at most, Courant {}", c.courant).c_str() : "",
      restarted ? " (restarted)" : "");
  if (ctx.ghosts.size() > 0)
    std::fprintf(stderr, "multizoom run: %zu SPH ghost particles from %s\n", ctx.ghosts.size(),
                 c.ghosts_file.string().c_str());

  if (!restarted) {
    // Morton order in memory: the hook the tree builds on (deterministic stable sort).
    std::array<double, 3> lo{};
    double size = 0;
    if (c.periodic) {
      lo = {0, 0, 0};
      size = std::max({ctx.box[0], ctx.box[1], ctx.box[2]});
    } else {
      bounding_cube(p.x.data(), p.y.data(), p.z.data(), p.size(), lo, size);
    }
    morton_reorder(p, lo, size);
    ctx.force_time = state.time;
    Prediction start;
    if (ctx.bg) start.a = c.cosmology.a_begin();
    compute_forces(ctx, p, start);
    {
      ScopedPhase t(ctx.timers, "checks");
      check_finite(p, ctx.hydro, state.step, state.time, last_ckpt);
    }
    if (ctx.zoom) {
      ScopedPhase t(ctx.timers, "zoom record");
      ctx.zoom->record_initial(state.time, p);
    }
  }

  Timeline timeline(c.out_dir / "timeline.csv",
                    restarted ? static_cast<long long>(state.step) : -1);
  const double wall_offset = state.wall_s;
  auto wall_now = [&] { return wall_offset + wall_seconds() - wall0; };
  auto record = [&](double dt_used) {
    ScopedPhase t(ctx.timers, "diagnostics");
    // Comoving runs: the time column is the scale factor (the contract), the energies those of
    // the comoving variables (p as velocities).
    const Diagnostics d = diagnostics(p);
    const double e = d.e_total();
    if (!std::isfinite(e))
      throw RunError(fmt::format(
          "step {} (time {}): the total energy is not finite (E_kin {}, E_pot {}, E_therm {}): "
          "overflowing values; nothing non-finite was written; the last good checkpoint is {}",
          state.step, state.time, d.e_kin, d.e_pot, d.e_therm, describe_checkpoint(last_ckpt)));
    if (conservative) {
      if (std::isnan(e_ref)) {
        e_ref = e;
        // |E0|, or the sum of the parts' magnitudes when they cancel (E0 near 0).
        e_scale = std::max(std::abs(e), 1e-3 * (d.e_kin + std::abs(d.e_pot) + d.e_therm));
      }
      const double drift = std::abs(e - e_ref) / e_scale;
      if (!energy_warned && e_scale > 0 && drift > c.energy_warning) {
        energy_warned = true;
        std::fprintf(stderr,
                     "warning: step %llu (time %g): the total energy has drifted by %.3g of its "
                     "initial value (diagnostics.energy_warning = %g): the time step or the "
                     "softening may be too coarse for this system\n",
                     static_cast<unsigned long long>(state.step), state.time, drift,
                     c.energy_warning);
      }
    }
    timeline.row(state.step, ctx.bg ? ctx.a_of(state.time) : state.time, dt_used, d, wall_now(),
                 e_clamp);
  };
  // Output writes name the last good checkpoint when they fail (a full disk).
  auto named_failure = [&](const RunError& e) {
    return RunError(fmt::format(
        "{}\n  nothing was committed under the final name; the last good checkpoint is {}",
        e.what(), describe_checkpoint(last_ckpt)));
  };
  auto write_due_snapshots_unchecked = [&]() {
    // Outputs due now that have not been written yet (state.next_output tracks them).
    std::size_t i = state.next_output;
    while (grid.output_due(i, state.time)) {
      ScopedPhase t(ctx.timers, "snapshots");
      const auto name = c.out_dir / fmt::format("snapshot_{:04d}.hdf5", i);
      // The header carries the requested output time: the state is at the grid time within
      // TimeGrid::tol() of it (a target near a grid point snaps to begin + k dt, e.g. 3 * 0.1 is
      // 0.30000000000000004), and users select snapshots by the time they asked for.
      if (ctx.bg) {
        // Snapshot velocities in GADGET's convention u = p / a^1.5, the physical internal energy
        // u = u~ / a^(3 (gamma - 1)); densities and smoothing lengths stay comoving.
        Particles out = p;
        const double a = ctx.a_of(grid.outputs[i]);
        const double f = std::pow(a, -1.5);
        for (auto* v : {&out.vx, &out.vy, &out.vz})
          for (double& x : *v) x *= f;
        if (ctx.hydro)
          for (std::size_t k = 0; k < out.size(); ++k)
            if (out.type[k] == static_cast<std::uint8_t>(Species::Gas))
              out.u[k] = cosmology::physical_energy(out.u[k], a, c.hydro.forces.gamma);
        io::write_snapshot(name, out, write_info(ctx, grid.outputs[i]));
      } else {
        io::write_snapshot(name, p, write_info(ctx, grid.outputs[i]));
      }
      ++i;
    }
    state.next_output = i;
  };
  auto write_due_snapshots = [&]() {
    try {
      write_due_snapshots_unchecked();
    } catch (const RunError& e) {
      throw named_failure(e);
    }
  };
  auto checkpoint = [&]() {
    ScopedPhase t(ctx.timers, "checkpoints");
    const auto file = c.out_dir / "checkpoints" / io::checkpoint_name(state.step);
    try {
      timeline.flush();
      state.wall_s = wall_now();
      state.step_limit = ctx.step_limit;
      if (ctx.zoom) ctx.zoom->before_checkpoint(state);
      set_counter(state, "energy_clamped", e_clamp);
      if (!std::isnan(e_ref)) {
        set_counter(state, "energy_reference", e_ref);
        set_counter(state, "energy_scale", e_scale);
      }
      io::write_checkpoint(file, p, state, ctx.ghosts);
    } catch (const RunError& e) {
      throw named_failure(e);
    }
    last_ckpt = file;
    // Older checkpoints go only once the new one is complete and verified.
    prune_checkpoints(c.out_dir / "checkpoints", c.checkpoint_keep);
  };

  if (!restarted) {
    record(0.0);
    state.next_output = 0;
    write_due_snapshots();
  } else {
    state.next_output = grid.next_output(state.time);
  }

  Progress progress(grid.steps_left(state.time));
  long long steps = 0;
  double last_ckpt_wall = wall_seconds();
  // A failure inside a step (a force solver's error, a lost write of the recorder) names the
  // step and the last good checkpoint, as the output writes do.
  try {
    while (!grid.finished(state.time)) {
      const double t_next = c.courant > 0 ? adaptive_stop(grid, state.time, ctx.step_limit, c)
                                          : grid.next_stop(state.time);
      const double h = t_next - state.time;
      // Kick and drift factors: h / 2, h, h / 2, or in comoving runs GADGET's integrals of dt / a
      // (gravity), dt / a^(3 (gamma - 1)) (SPH accelerations), dt / a^2 (drift, and du~/dt over
      // the half steps) (the scale factors from a_begin each time).
      double k0 = 0.5 * h, dr = h, k1 = 0.5 * h;
      double hk0 = k0, hk1 = k1, e0 = k0, e1 = k1;
      Prediction pred{0.5 * h, 0.5 * h, 0.5 * h, 1.0};
      if (ctx.bg) {
        const auto f =
            cosmology::kdk_factors(*ctx.bg, ctx.a_of(state.time), ctx.a_of(state.time + 0.5 * h),
                                   ctx.a_of(t_next), c.hydro.forces.gamma);
        k0 = f.kick0;
        dr = f.drift;
        k1 = f.kick1;
        hk0 = f.hydro_kick0;
        hk1 = f.hydro_kick1;
        e0 = f.energy0;
        e1 = f.energy1;
        pred = {k1, hk1, e1, f.a1};
      }
      {
        ScopedPhase t(ctx.timers, "kick/drift");
        e_clamp += kick(p, k0, hk0, e0, ctx.hydro);
        drift(p, dr, ctx.box, c.periodic);
        // Ghosts carry velocities in the particles' convention (momenta in comoving runs): the
        // same drift factor.
        drift(ctx.ghosts, dr, ctx.box, c.periodic);
      }
      if (ctx.zoom) {
        ScopedPhase t(ctx.timers, "zoom replay");
        ctx.zoom->after_drift(p);
      }
      ctx.force_time = t_next;
      compute_forces(ctx, p, pred);
      {
        ScopedPhase t(ctx.timers, "kick/drift");
        e_clamp += kick(p, k1, hk1, e1, ctx.hydro);
      }
      state.time = t_next;
      ++state.step;
      ++steps;
      {
        ScopedPhase t(ctx.timers, "checks");
        check_finite(p, ctx.hydro, state.step, state.time, last_ckpt);
      }
      if (ctx.zoom) {
        ScopedPhase t(ctx.timers, "zoom record");
        ctx.zoom->after_step(state.step, state.time, p, ctx.ghosts);
      }
      const bool due = grid.output_due(state.next_output, state.time);
      if (due || state.step % static_cast<std::uint64_t>(c.timeline_every) == 0 ||
          grid.finished(state.time))
        record(h);
      write_due_snapshots();
      const bool step_ckpt = c.checkpoint_every > 0 &&
                             state.step % static_cast<std::uint64_t>(c.checkpoint_every) == 0;
      const bool wall_ckpt =
          c.checkpoint_seconds > 0 && wall_seconds() - last_ckpt_wall >= c.checkpoint_seconds;
      if ((step_ckpt || wall_ckpt) && !grid.finished(state.time)) {
        checkpoint();
        last_ckpt_wall = wall_seconds();
      }
      progress.update(state.step, state.time);
    }
  } catch (const RunError& e) {
    if (std::string(e.what()).find("last good checkpoint") != std::string::npos) throw;
    throw RunError(fmt::format("{}\n  (in step {} from time {}); the last good checkpoint is {}",
                               e.what(), state.step + 1, state.time,
                               describe_checkpoint(last_ckpt)));
  }
  checkpoint();
  timeline.flush();
  progress.finish(state.step, state.time);
  if (ctx.zoom) ctx.zoom->finish(p);
  if (ctx.hydro_unconverged > 0)
    std::fprintf(stderr,
                 "warning: %zu smoothing-length iterations stopped at hydro.max_iterations\n",
                 ctx.hydro_unconverged);
  const double total = wall_seconds() - wall0;
  std::fprintf(stderr, "%s", ctx.timers.table(total).c_str());
  return steps;
}

}  // namespace multizoom::leapfrog
