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
#include "multizoom/zoom/module.hpp"
#include "multizoom/zoom/params.hpp"
#include "multizoom/zoom/recorder.hpp"
#include "multizoom/zoom/replay.hpp"

namespace multizoom::zoom {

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

// The module: the replay (when replay.enabled) and the recorder (when record.enabled).
class ZoomModule final : public module::Module {
 public:
  ZoomModule(const RecordParams& record, const ReplayParams& replay, const module::Frame& f,
             const Particles& p);
  ~ZoomModule() override {
    if (log_) std::fclose(log_);
  }
  ZoomModule(const ZoomModule&) = delete;
  ZoomModule& operator=(const ZoomModule&) = delete;

  std::string name() const override { return "zoom"; }
  bool closed() const override { return replay_ == nullptr; }
  void start(module::World& w, double t) override;
  void resume(module::World& w, const module::State& s) override;
  // After a drift: particles that left the region are removed.
  void after_drift(module::World& w, const module::Interval& /*iv*/) override {
    if (!replay_) return;
    const Particles& p = w.particles();
    step_out_ += w.remove_if([&](std::size_t i) { return replay_->leaves(p, i, totals_, false); });
  }
  void add_forces(double t, const module::Targets& tg) override {
    if (replay_) replay_->add_external(t, tg.x, tg.y, tg.z, tg.n, tg.ax, tg.ay, tg.az);
  }
  void after_initial_forces(module::World& w, double t) override {
    if (recorder_) recorder_->record(0, t, w.particles(), external());
  }
  void after_step(module::World& w, const module::Interval& iv) override;
  void save(module::State& s) override;
  void finish(module::World& w) override;

 private:
  zoom::ExternalField external() {
    if (!replay_) return {};
    return [this](double tt, const double* x, const double* y, const double* z, std::size_t n,
                  double* ax, double* ay,
                  double* az) { replay_->add_external(tt, x, y, z, n, ax, ay, az); };
  }
  void open_recorder(const Particles& p);
  void log_row(std::uint64_t step, double t, std::size_t n, std::size_t ghosts);
  void flush_log();  // zoom.csv to disk; RunError with the system's error text on failure

  const module::Frame& f_;
  RecordParams record_;
  std::unique_ptr<zoom::Recorder> recorder_;
  std::unique_ptr<zoom::Replay> replay_;
  zoom::FlowTotals totals_;
  std::size_t step_in_ = 0, step_out_ = 0, step_inflow_recorded_ = 0;
  std::FILE* log_ = nullptr;
};

// Opens the replay (validating the region and times against the run) and sets up the recorder.
ZoomModule::ZoomModule(const RecordParams& record, const ReplayParams& replay,
                       const module::Frame& f, const Particles& p)
    : f_(f), record_(record) {
  const std::array<double, 3>& box = f.box;
  if (replay.enabled) {
    zoom::ReplayParams rp = replay;
    if (!f.hydro_configured) rp.outflow_margin = 0;  // the margin is for SPH (docs/multizoom.md)
    gravity::Params gp = f.gravity;
    gp.G = f.units.G;
    if (f.periodic) gp.box = box[0];
    replay_ = std::make_unique<zoom::Replay>(rp, gp);
    if (f.comoving()) {
      // Velocities are momenta p = a^2 dx/dt: sources drift by int dt / a^2, as the particles.
      const cosmology::Background* bg = f.background;
      const double a0 = f.a_begin, t0 = f.t_begin;
      replay_->set_drift([bg, a0, t0](double ta, double tb) {
        const double aa = bg->advance(a0, std::max(0.0, ta - t0));
        const double ab = bg->advance(a0, std::max(0.0, tb - t0));
        return ta <= tb ? bg->drift_factor(aa, ab) : -bg->drift_factor(ab, aa);
      });
    }
    const auto& h = replay_->header();
    const auto& t = replay_->times();
    const double tol = 1e-9 * std::max(1.0, std::abs(f.t_begin));
    if (f.t_begin < t.front() - tol || f.t_end > t.back() + tol)
      throw InputError(
          fmt::format("{}: time.begin/end [{}, {}] must lie within the recorded "
                      "times [{}, {}] of replay.dir {}",
                      f.origin, f.t_begin, f.t_end, t.front(), t.back(), replay.dir.string()));
    if (!replay_->record_at(f.t_begin, tol))
      throw InputError(fmt::format(
          "{}: time.begin {} is not a record time of replay.dir {} "
          "(records at {}, {}, ...)",
          f.origin, f.t_begin, replay.dir.string(), t.front(), t.size() > 1 ? t[1] : t.front()));
    const double ratio = h.parent_dt / f.dt;
    if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio || std::round(ratio) < 1)
      throw InputError(
          fmt::format("{}: time.dt {} must divide the parent's step {} (replay.dir "
                      "{}) a whole number of times",
                      f.origin, f.dt, h.parent_dt, replay.dir.string()));
    if (h.periodic != f.periodic || (f.periodic && box != h.box))
      throw InputError(
          fmt::format("{}: box: the replay needs the parent's box ({}, size {}) as "
                      "the top-level frame; this run has {} size {}",
                      f.origin, h.periodic ? "periodic" : "isolated", h.box[0],
                      f.periodic ? "periodic" : "isolated", box[0]));
    if (f.comoving() != h.comoving)
      throw InputError(fmt::format("{}: cosmology.enabled must match the parent's (replay.dir {})",
                                   f.origin, replay.dir.string()));
  }
  if (record.enabled) open_recorder(p);
}

void ZoomModule::open_recorder(const Particles& p) {
  const std::array<double, 3>& box = f_.box;
  io::BoundaryHeader h;
  h.box = box;
  h.periodic = f_.periodic;
  h.comoving = f_.comoving();
  h.parent_dt = f_.dt;
  h.parent_softening = f_.gravity.softening;
  h.parent_config = f_.config_yaml;
  h.units = f_.units;
  Periodicity per;
  if (f_.periodic) per.box = box;
  const zoom::Region region = zoom::Region::centred(record_.center, record_.size);
  // An isolated parent with a known box (box.size or the ICs' BoxSize): the region inside it,
  // as in periodic boxes (the recorder checks those).
  for (int d = 0; d < 3; ++d)
    if (!f_.periodic && box[d] > 0 &&
        (region.lo[d] < 0 || region.lo[d] + region.size > box[d] * (1 + 1e-12)))
      throw InputError(fmt::format(
          "{}: record.center, record.size: the region [{}, {}] along {} must lie inside the "
          "box [0, {}]",
          f_.origin, region.lo[d], region.lo[d] + region.size, "xyz"[d], box[d]));
  h.mean_density =
      replay_ ? replay_->header().mean_density : mean_density(p, box, f_.periodic, &region);
  try {
    recorder_ = std::make_unique<zoom::Recorder>(record_, h, f_.out_dir / "boundary", *f_.solver,
                                                 f_.kernel, per, p.size());
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", f_.origin, e.what()));
  }
  if (replay_) {
    const auto& r = recorder_->region();
    const auto& outer = replay_->region();
    for (int d = 0; d < 3; ++d)
      if (r.lo[d] < outer.lo[d] || r.lo[d] + r.size > outer.lo[d] + outer.size)
        throw InputError(
            fmt::format("{}: record: the region must lie inside the replayed "
                        "region [{}, {}] along {}",
                        f_.origin, outer.lo[d], outer.lo[d] + outer.size, "xyz"[d]));
  }
}

// Fresh run: ghosts of the first record, ICs outside the region dropped, recorder started.
void ZoomModule::start(module::World& w, double t) {
  Particles& p = w.particles();
  if (replay_) {
    const std::size_t before = p.size();
    zoom::FlowTotals dropped;
    w.remove_if([&](std::size_t i) { return replay_->leaves(p, i, dropped, true); });
    if (p.size() != before)
      std::fprintf(stderr, "note: %zu initial particles outside the replayed region dropped\n",
                   before - p.size());
    if (p.size() == 0)
      throw InputError(fmt::format("{}: no initial particle lies inside the replayed region",
                                   f_.ics_file.string()));
    const auto k = replay_->record_at(t, 1e-9 * std::max(1.0, std::abs(t)));
    w.ghosts() = replay_->ghosts(*k);
  }
  if (recorder_) recorder_->start(p);
  log_ = std::fopen((f_.out_dir / "zoom.csv").c_str(), "w");
  if (!log_) throw RunError(fmt::format("{}: cannot write", (f_.out_dir / "zoom.csv").string()));
  std::fputs(kLogHeader, log_);
}

// Restart: totals from the checkpoint, recorder resumed at the checkpoint's step, zoom.csv rows
// up to the checkpoint kept.
void ZoomModule::resume(module::World& w, const module::State& s) {
  totals_.in_n = s.get_double("in_n", 0.0);
  totals_.in_mass = s.get_double("in_mass", 0.0);
  totals_.out_n = s.get_double("out_n", 0.0);
  totals_.out_mass = s.get_double("out_mass", 0.0);
  const std::uint64_t step = w.step();
  if (recorder_) recorder_->resume(step, w.particles());
  const auto file = f_.out_dir / "zoom.csv";
  std::vector<std::string> kept;
  {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      char* end = nullptr;
      const long long st = std::strtoll(line.c_str(), &end, 10);
      if (end != line.c_str() && *end == ',' && st <= static_cast<long long>(step))
        kept.push_back(line);
    }
  }
  log_ = std::fopen(file.c_str(), "w");
  if (!log_) throw RunError(fmt::format("{}: cannot write", file.string()));
  std::fputs(kLogHeader, log_);
  for (const auto& l : kept) std::fprintf(log_, "%s\n", l.c_str());
}

void ZoomModule::log_row(std::uint64_t step, double t, std::size_t n, std::size_t ghosts) {
  if (!log_) return;
  std::fprintf(log_, "%llu,%.17g,%zu,%zu,%zu,%zu,%zu,%.17g,%.17g,%.17g,%.17g\n",
               static_cast<unsigned long long>(step), t, n, step_in_, step_out_, ghosts,
               step_inflow_recorded_, totals_.in_n, totals_.in_mass, totals_.out_n,
               totals_.out_mass);
  step_in_ = step_out_ = step_inflow_recorded_ = 0;
}

// After a complete step at time t: the record of t is applied (inflow, ghosts), then this run's
// own record is taken.
void ZoomModule::after_step(module::World& w, const module::Interval& iv) {
  const double t = iv.t1;
  if (replay_) {
    if (auto k = replay_->record_at(t, 1e-9 * std::max(1.0, std::abs(t)))) {
      step_in_ += w.add(replay_->inflow(*k, w.ids().counter(), totals_));
      w.ghosts() = replay_->ghosts(*k);
    }
  }
  if (recorder_)
    step_inflow_recorded_ = recorder_->record(iv.step, t, w.particles(), external()).inflow;
  log_row(iv.step, t, w.particles().size(), w.ghosts().size());
}

void ZoomModule::flush_log() {
  if (log_ && (std::fflush(log_) != 0 || std::ferror(log_)))
    throw RunError(fmt::format("{}: write failed: {}", (f_.out_dir / "zoom.csv").string(),
                               std::strerror(errno)));
}

// Before a checkpoint: buffered records flushed, totals stored.
void ZoomModule::save(module::State& s) {
  if (recorder_) recorder_->flush();
  flush_log();
  s.set("in_n", totals_.in_n);
  s.set("in_mass", totals_.in_mass);
  s.set("out_n", totals_.out_n);
  s.set("out_mass", totals_.out_mass);
}

void ZoomModule::finish(module::World& w) {
  if (recorder_) recorder_->flush();
  flush_log();
  if (replay_)
    std::fprintf(stderr,
                 "zoom: %zu particles inside at the end; inflow %.0f particles (mass %.6g), "
                 "outflow %.0f particles (mass %.6g)\n",
                 w.particles().size(), totals_.in_n, totals_.in_mass, totals_.out_n,
                 totals_.out_mass);
  if (recorder_)
    std::fprintf(stderr, "zoom: boundary recorded in %s (%d^3 tidal nodes)\n",
                 (f_.out_dir / "boundary").c_str(), recorder_->grid());
}

}  // namespace

config::Schema schema() {
  config::Schema s;
  s.add(record_schema());
  s.add(replay_schema());
  return s;
}

std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p) {
  const RecordParams record = parse_record(used["record"], frame.origin);
  const ReplayParams replay = parse_replay(used["replay"], frame.origin, "");
  if (!record.enabled && !replay.enabled) return nullptr;
  return std::make_unique<ZoomModule>(record, replay, frame, p);
}

}  // namespace multizoom::zoom
