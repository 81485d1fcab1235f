#include "zoom_driver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/cosmology/background.hpp"

namespace multizoom::leapfrog {

namespace {

constexpr const char* kLogHeader =
    "step,time,particles,inserted,removed,ghosts,recorded_inflow,in_n_total,in_mass_total,"
    "out_n_total,out_mass_total\n";

double mean_density(const Particles& p, const std::array<double, 3>& box, bool periodic,
                    const zoom::Region* region) {
  double m = 0;
  if (periodic) {
    for (double x : p.mass) m += x;
    return m / (box[0] * box[1] * box[2]);
  }
  if (!region) return 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (region->contains(p.x[i], p.y[i], p.z[i])) m += p.mass[i];
  return m / std::pow(region->size, 3);
}

}  // namespace

ZoomDriver::ZoomDriver(const RunConfig& c, const gravity::Solver& solver,
                       const std::array<double, 3>& box, const Particles& p,
                       const std::string& config_yaml)
    : c_(c) {
  if (c.replay.enabled) {
    gravity::Params gp = c.gravity;
    gp.G = c.units.G;
    if (c.periodic) gp.box = box[0];
    zoom::ReplayParams rp = c.replay;
    if (!c.hydro.enabled) rp.outflow_margin = 0;  // the margin is for SPH (docs/multizoom.md)
    replay_ = std::make_unique<zoom::Replay>(rp, gp);
    if (c.cosmology.enabled) {
      // Velocities are momenta p = a^2 dx/dt: sources drift by int dt / a^2, as the particles.
      auto bg = std::make_shared<cosmology::Background>(c.cosmology.densities);
      const double a0 = c.cosmology.a_begin(), t0 = c.t_begin;
      replay_->set_drift([bg, a0, t0](double ta, double tb) {
        const double aa = bg->advance(a0, std::max(0.0, ta - t0));
        const double ab = bg->advance(a0, std::max(0.0, tb - t0));
        return ta <= tb ? bg->drift_factor(aa, ab) : -bg->drift_factor(ab, aa);
      });
    }
    const auto& h = replay_->header();
    const auto& t = replay_->times();
    const double tol = 1e-9 * std::max(1.0, std::abs(c.t_begin));
    if (c.t_begin < t.front() - tol || c.t_end > t.back() + tol)
      throw InputError(
          fmt::format("{}: time.begin/end [{}, {}] must lie within the recorded "
                      "times [{}, {}] of replay.dir {}",
                      c.origin, c.t_begin, c.t_end, t.front(), t.back(), c.replay.dir.string()));
    if (!replay_->record_at(c.t_begin, tol))
      throw InputError(fmt::format(
          "{}: time.begin {} is not a record time of replay.dir {} "
          "(records at {}, {}, ...)",
          c.origin, c.t_begin, c.replay.dir.string(), t.front(), t.size() > 1 ? t[1] : t.front()));
    const double ratio = h.parent_dt / c.dt;
    if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio || std::round(ratio) < 1)
      throw InputError(
          fmt::format("{}: time.dt {} must divide the parent's step {} (replay.dir "
                      "{}) a whole number of times",
                      c.origin, c.dt, h.parent_dt, c.replay.dir.string()));
    if (h.periodic != c.periodic || (c.periodic && box != h.box))
      throw InputError(
          fmt::format("{}: box: the replay needs the parent's box ({}, size {}) as "
                      "the top-level frame; this run has {} size {}",
                      c.origin, h.periodic ? "periodic" : "isolated", h.box[0],
                      c.periodic ? "periodic" : "isolated", box[0]));
    if (c.cosmology.enabled != h.comoving)
      throw InputError(fmt::format("{}: cosmology.enabled must match the parent's (replay.dir {})",
                                   c.origin, c.replay.dir.string()));
  }
  if (c.record.enabled) {
    io::BoundaryHeader h;
    h.box = box;
    h.periodic = c.periodic;
    h.comoving = c.cosmology.enabled;
    h.parent_dt = c.dt;
    h.parent_softening = c.gravity.softening;
    h.parent_config = config_yaml;
    h.units = c.units;
    Periodicity per;
    if (c.periodic) per.box = box;
    const zoom::Region region = zoom::Region::centred(c.record.center, c.record.size);
    // An isolated parent with a known box (box.size or the ICs' BoxSize): the region inside it,
    // as in periodic boxes (the recorder checks those).
    for (int d = 0; d < 3; ++d)
      if (!c.periodic && box[d] > 0 &&
          (region.lo[d] < 0 || region.lo[d] + region.size > box[d] * (1 + 1e-12)))
        throw InputError(fmt::format(
            "{}: record.center, record.size: the region [{}, {}] along {} must lie inside the "
            "box [0, {}]",
            c.origin, region.lo[d], region.lo[d] + region.size, "xyz"[d], box[d]));
    h.mean_density =
        replay_ ? replay_->header().mean_density : mean_density(p, box, c.periodic, &region);
    try {
      recorder_ = std::make_unique<zoom::Recorder>(c.record, h, c.out_dir / "boundary", solver,
                                                   c.hydro.density.kernel, per, p.size());
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", c.origin, e.what()));
    }
    if (replay_) {
      const auto& r = recorder_->region();
      const auto& outer = replay_->region();
      for (int d = 0; d < 3; ++d)
        if (r.lo[d] < outer.lo[d] || r.lo[d] + r.size > outer.lo[d] + outer.size)
          throw InputError(
              fmt::format("{}: record: the region must lie inside the replayed "
                          "region [{}, {}] along {}",
                          c.origin, outer.lo[d], outer.lo[d] + outer.size, "xyz"[d]));
    }
  }
}

ZoomDriver::~ZoomDriver() {
  if (log_) std::fclose(log_);
}

void ZoomDriver::start_fresh(Particles& p, Particles& ghosts, double t) {
  if (!active()) return;
  if (replay_) {
    const std::size_t before = p.size();
    zoom::FlowTotals dropped;
    replay_->remove_outside(p, dropped, true);
    if (p.size() != before)
      std::fprintf(stderr, "note: %zu initial particles outside the replayed region dropped\n",
                   before - p.size());
    if (p.size() == 0)
      throw InputError(fmt::format("{}: no initial particle lies inside the replayed region",
                                   c_.ics_file.string()));
    const auto k = replay_->record_at(t, 1e-9 * std::max(1.0, std::abs(t)));
    ghosts = replay_->ghosts(*k);
    for (std::uint64_t id : p.id) next_id_ = std::max(next_id_, id + 1);
  }
  if (recorder_) recorder_->start(p);
  log_ = std::fopen((c_.out_dir / "zoom.csv").c_str(), "w");
  if (!log_) throw RunError(fmt::format("{}: cannot write", (c_.out_dir / "zoom.csv").string()));
  std::fputs(kLogHeader, log_);
}

void ZoomDriver::resume(const Particles& p, const io::RunState& s) {
  if (!active()) return;
  for (const auto& [k, v] : s.counters) {
    if (k == "zoom_next_id") next_id_ = static_cast<std::uint64_t>(v);
    if (k == "zoom_in_n") totals_.in_n = v;
    if (k == "zoom_in_mass") totals_.in_mass = v;
    if (k == "zoom_out_n") totals_.out_n = v;
    if (k == "zoom_out_mass") totals_.out_mass = v;
  }
  if (recorder_) recorder_->resume(s.step, p);
  // zoom.csv: rows up to the checkpoint kept, the run appends.
  const auto file = c_.out_dir / "zoom.csv";
  std::vector<std::string> kept;
  {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      char* end = nullptr;
      const long long st = std::strtoll(line.c_str(), &end, 10);
      if (end != line.c_str() && *end == ',' && st <= static_cast<long long>(s.step))
        kept.push_back(line);
    }
  }
  log_ = std::fopen(file.c_str(), "w");
  if (!log_) throw RunError(fmt::format("{}: cannot write", file.string()));
  std::fputs(kLogHeader, log_);
  for (const auto& l : kept) std::fprintf(log_, "%s\n", l.c_str());
}

void ZoomDriver::add_tidal(double t, Particles& p) {
  if (replay_)
    replay_->add_external(t, p.x.data(), p.y.data(), p.z.data(), p.size(), p.ax.data(), p.ay.data(),
                          p.az.data());
}

void ZoomDriver::after_drift(Particles& p) {
  if (replay_) step_out_ += replay_->remove_outside(p, totals_);
}

void ZoomDriver::log_row(std::uint64_t step, double t, std::size_t n, std::size_t ghosts) {
  if (!log_) return;
  std::fprintf(log_, "%llu,%.17g,%zu,%zu,%zu,%zu,%zu,%.17g,%.17g,%.17g,%.17g\n",
               static_cast<unsigned long long>(step), t, n, step_in_, step_out_, ghosts,
               step_inflow_recorded_, totals_.in_n, totals_.in_mass, totals_.out_n,
               totals_.out_mass);
  step_in_ = step_out_ = step_inflow_recorded_ = 0;
}

void ZoomDriver::after_step(std::uint64_t step, double t, Particles& p, Particles& ghosts) {
  if (!active()) return;
  if (replay_) {
    if (auto k = replay_->record_at(t, 1e-9 * std::max(1.0, std::abs(t)))) {
      step_in_ += replay_->insert_inflow(*k, p, next_id_, totals_);
      ghosts = replay_->ghosts(*k);
    }
  }
  if (recorder_) {
    zoom::ExternalField ext;
    if (replay_)
      ext = [this](double tt, const double* x, const double* y, const double* z, std::size_t n,
                   double* ax, double* ay,
                   double* az) { replay_->add_external(tt, x, y, z, n, ax, ay, az); };
    step_inflow_recorded_ = recorder_->record(step, t, p, ext).inflow;
  }
  log_row(step, t, p.size(), ghosts.size());
}

void ZoomDriver::record_initial(double t, const Particles& p) {
  if (!recorder_) return;
  zoom::ExternalField ext;
  if (replay_)
    ext = [this](double tt, const double* x, const double* y, const double* z, std::size_t n,
                 double* ax, double* ay,
                 double* az) { replay_->add_external(tt, x, y, z, n, ax, ay, az); };
  recorder_->record(0, t, p, ext);
}

void ZoomDriver::flush_log() {
  if (log_ && (std::fflush(log_) != 0 || std::ferror(log_)))
    throw RunError(fmt::format("{}: write failed: {}", (c_.out_dir / "zoom.csv").string(),
                               std::strerror(errno)));
}

void ZoomDriver::before_checkpoint(io::RunState& s) {
  if (!active()) return;
  if (recorder_) recorder_->flush();
  flush_log();
  s.counters = {{"zoom_next_id", static_cast<double>(next_id_)},
                {"zoom_in_n", totals_.in_n},
                {"zoom_in_mass", totals_.in_mass},
                {"zoom_out_n", totals_.out_n},
                {"zoom_out_mass", totals_.out_mass}};
}

void ZoomDriver::finish(const Particles& p) {
  if (!active()) return;
  if (recorder_) recorder_->flush();
  flush_log();
  if (replay_)
    std::fprintf(stderr,
                 "zoom: %zu particles inside at the end; inflow %.0f particles (mass %.6g), "
                 "outflow %.0f particles (mass %.6g)\n",
                 p.size(), totals_.in_n, totals_.in_mass, totals_.out_n, totals_.out_mass);
  if (recorder_)
    std::fprintf(stderr, "zoom: boundary recorded in %s (%d^3 tidal nodes)\n",
                 (c_.out_dir / "boundary").c_str(), recorder_->grid());
}

}  // namespace multizoom::leapfrog
