// One step of the run: the kick-drift-kick leapfrog with the modules' verbs in their
// operator-split order (docs/step.md), and the force computation.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "driver.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/cosmology/comoving.hpp"

namespace multizoom::run {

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

StepFactors Driver::factors(double t0, double t1) const {
  // Kick and drift factors: h / 2, h, h / 2, or in comoving runs GADGET's integrals of dt / a
  // (gravity), dt / a^(3 (gamma - 1)) (SPH accelerations), dt / a^2 (drift, and du~/dt over the
  // half steps) (the scale factors from a_begin each time).
  const double h = t1 - t0;
  StepFactors f;
  f.k0 = 0.5 * h;
  f.dr = h;
  f.k1 = 0.5 * h;
  f.hk0 = f.k0;
  f.hk1 = f.k1;
  f.e0 = f.k0;
  f.e1 = f.k1;
  f.pred = {0.5 * h, 0.5 * h, 0.5 * h, 1.0};
  f.interval = {state_.step + 1, t0, t1, 1.0, 1.0, h};
  if (bg_) {
    const double a0 = frame_.a_of(t0), a1 = frame_.a_of(t1);
    const auto k =
        cosmology::kdk_factors(*bg_, a0, frame_.a_of(t0 + 0.5 * h), a1, c_.hydro.forces.gamma);
    f.k0 = k.kick0;
    f.dr = k.drift;
    f.k1 = k.kick1;
    f.hk0 = k.hydro_kick0;
    f.hk1 = k.hydro_kick1;
    f.e0 = k.energy0;
    f.e1 = k.energy1;
    f.pred = {k.kick1, k.hydro_kick1, k.energy1, k.a1};
    f.interval.a0 = a0;
    f.interval.a1 = a1;
    f.interval.drift = k.drift;
  }
  return f;
}

// Kick, drift (particles and ghosts), the modules after the drift, forces at t1, kick, the
// modules' source terms over the step, then the clock and the modules after the step.
void Driver::step(double t_next) {
  const StepFactors f = factors(state_.time, t_next);
  {
    ScopedPhase t(timers_, "kick/drift");
    e_clamp_ += kick(p_, f.k0, f.hk0, f.e0, hydro_);
    drift(p_, f.dr, box_, c_.periodic);
    // Ghosts carry velocities in the particles' convention (momenta in comoving runs): the same
    // drift factor.
    drift(ghosts_, f.dr, box_, c_.periodic);
  }
  world_->neighbours().clear();  // positions moved: neighbour indices expire
  each_module("step", [&](module::Module& m) { m.after_drift(*world_, f.interval); });
  force_time_ = t_next;
  compute_forces(f.pred);
  {
    ScopedPhase t(timers_, "kick/drift");
    e_clamp_ += kick(p_, f.k1, f.hk1, f.e1, hydro_);
  }
  each_module("sources", [&](module::Module& m) { m.sources(*world_, f.interval); });
  state_.time = t_next;
  ++state_.step;
  world_->set_clock(state_.step, state_.time);
  check_finite();
  each_module("step", [&](module::Module& m) { m.after_step(*world_, f.interval); });
}

// Gravity, the modules' forces, then SPH on its active set with the predicted state, then the
// per-particle step limits.
void Driver::compute_forces(const Prediction& pred) {
  {
    ScopedPhase t(timers_, "gravity");
    if (c_.gravity.enabled)
      gravity::compute_self_gravity(*solver_, p_, have_forces_);
    else
      gravity::clear_gravity(p_);
  }
  const module::Targets tg{p_.x.data(),  p_.y.data(),  p_.z.data(), p_.ax.data(),
                           p_.ay.data(), p_.az.data(), p_.size()};
  each_module("forces", [&](module::Module& m) { m.add_forces(force_time_, tg); });
  if (hydro_) hydro_forces(pred);
  have_forces_ = true;
  if (adaptive_) reduce_step_limits();
}

// SPH on the active set (all gas, narrowed by the modules). `pred.h` > 0: the velocities and
// energies are at the half step and SPH sees them predicted to the full step (v + h/2 a,
// u + h/2 du/dt with the previous rates), as the viscosity needs synchronous velocities; the
// particles' own state is not touched. Comoving runs: SPH on comoving positions and densities,
// with the momenta p as velocities and the entropic energy u~ (sph::ComovingFactors at pred.a).
void Driver::hydro_forces(const Prediction& pred) {
  ScopedPhase t(timers_, "hydro");
  const std::size_t np = p_.size();
  sph_members_.clear();
  for (std::size_t i = 0; i < np; ++i)
    if (p_.type[i] == static_cast<std::uint8_t>(Species::Gas)) sph_members_.push_back(i);
  for (const auto& m : modules_) m->select_sph(p_, sph_members_);
  sph::Kinematics kin;  // p's own arrays
  const double h = pred.h;
  if (h > 0) {
    for (auto* v : {&pvx_, &pvy_, &pvz_, &pu_}) v->resize(np);
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(np);
    if (!bg_) {
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        pvx_[i] = p_.vx[i] + h * (p_.ax[i] + p_.hax[i]);
        pvy_[i] = p_.vy[i] + h * (p_.ay[i] + p_.hay[i]);
        pvz_[i] = p_.vz[i] + h * (p_.az[i] + p_.haz[i]);
        pu_[i] = std::max(0.0, p_.u[i] + h * p_.dudt[i]);
      }
    } else {
      const double kh = pred.hydro, ke = pred.energy;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        pvx_[i] = p_.vx[i] + (h * p_.ax[i] + kh * p_.hax[i]);
        pvy_[i] = p_.vy[i] + (h * p_.ay[i] + kh * p_.hay[i]);
        pvz_[i] = p_.vz[i] + (h * p_.az[i] + kh * p_.haz[i]);
        pu_[i] = std::max(0.0, p_.u[i] + ke * p_.dudt[i]);
      }
    }
    kin = {pvx_.data(), pvy_.data(), pvz_.data(), pu_.data()};
  }
  Periodicity per;
  if (c_.periodic) per.box = box_;
  sph::HydroParams hp = c_.hydro;
  if (bg_) hp.forces.comoving = sph::comoving_factors(pred.a, bg_->hubble(pred.a), hp.forces.gamma);
  std::span<double> hov;
  if (adaptive_ && c_.courant > 0) {
    h_over_vsig_.assign(np, INFINITY);
    hov = h_over_vsig_;
  }
  const auto st = sph::hydro_step(p_, sph_members_, ghosts_, per, hp, hydro_ws_, kin, hov);
  hydro_unconverged_ += st.density.not_converged;
}

// The adaptive step's limit: the smallest of the per-particle limits (SPH's Courant condition
// C H_i / v_sig,i and the modules'), reduced over ranks. C min_i(x_i) = min_i(C x_i) exactly
// (rounding is monotonic), so this equals the former global C min_i H_i / v_sig,i bit for bit.
void Driver::reduce_step_limits() {
  const std::size_t np = p_.size();
  dt_max_.assign(np, INFINITY);
  if (hydro_ && c_.courant > 0)
    for (std::size_t i : sph_members_) dt_max_[i] = c_.courant * h_over_vsig_[i];
  for (const auto& m : modules_) m->limit_steps(p_, dt_max_);
  double lim = INFINITY;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(np);
#pragma omp parallel for schedule(static) reduction(min : lim) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) lim = std::min(lim, dt_max_[i]);
  step_limit_ = frame_.comm.min(lim);
}

}  // namespace multizoom::run
