#pragma once
// The run loop's side of the multi-zoom method (private to the leapfrog library): recording a
// region's boundary (record section) and replaying a parent's recording (replay section), with
// the flow totals kept in the checkpoint and zoom.csv (one row per step).
#include <cstdio>
#include <memory>
#include <optional>

#include "multizoom/io/checkpoint.hpp"
#include "multizoom/leapfrog/run_config.hpp"
#include "multizoom/zoom/recorder.hpp"
#include "multizoom/zoom/replay.hpp"

namespace multizoom::leapfrog {

class ZoomDriver {
 public:
  // Opens the replay (validating the region and times against the run) and sets up the recorder;
  // `p` gives the mean density (periodic box, or the region's when isolated).
  ZoomDriver(const RunConfig& c, const gravity::Solver& solver, const std::array<double, 3>& box,
             const Particles& p, const std::string& config_yaml);
  ~ZoomDriver();
  ZoomDriver(const ZoomDriver&) = delete;
  ZoomDriver& operator=(const ZoomDriver&) = delete;
  bool active() const { return recorder_ || replay_; }
  bool replaying() const { return replay_ != nullptr; }
  // Fresh run: ghosts of the first record, ICs outside the region dropped, recorder started.
  void start_fresh(Particles& p, Particles& ghosts, double t);
  // Restart: counters from the checkpoint, recorder resumed at the checkpoint's step.
  void resume(const Particles& p, const io::RunState& s);
  // Adds the replayed tidal field at time t to the gravitational accelerations.
  void add_tidal(double t, Particles& p);
  // After a drift: particles that left the region are removed.
  void after_drift(Particles& p);
  // After a complete step at time t: the record of t is applied (inflow, ghosts), then this run's
  // own record is taken.
  void after_step(std::uint64_t step, double t, Particles& p, Particles& ghosts);
  // The initial record (fresh runs, after the first force computation).
  void record_initial(double t, const Particles& p);
  // Before a checkpoint: buffered records flushed, counters stored in the state.
  void before_checkpoint(io::RunState& s);
  // At the end: flush and print the summary.
  void finish(const Particles& p);

 private:
  void log_row(std::uint64_t step, double t, std::size_t n, std::size_t ghosts);
  void flush_log();  // zoom.csv to disk; RunError with the system's error text on failure
  const RunConfig& c_;
  std::unique_ptr<zoom::Recorder> recorder_;
  std::unique_ptr<zoom::Replay> replay_;
  zoom::FlowTotals totals_;
  std::uint64_t next_id_ = 0;
  std::size_t step_in_ = 0, step_out_ = 0, step_inflow_recorded_ = 0;
  std::FILE* log_ = nullptr;
};

}  // namespace multizoom::leapfrog
