#pragma once
/// The time grid of a fixed-step run: steps of dt from time.begin, shortened only to land exactly
/// on output times and time.end that fall between grid points. Grid times are computed as
/// begin + k dt (never accumulated), so a run stopped and restarted at a grid point or an output
/// time takes exactly the steps of an unbroken run.
#include <cstddef>
#include <vector>

namespace multizoom::run {

/// Fixed-step time grid with output times.
struct TimeGrid {
  double begin = 0.0;           ///< time.begin
  double dt = 0.0;              ///< time.dt
  double end = 0.0;             ///< time.end
  std::vector<double> outputs;  ///< sorted output times

  /// Times closer than this are the same time (1e-9 dt).
  double tol() const { return 1e-9 * dt; }
  /// Index of the last grid point at or before t.
  long long grid_index(double t) const;
  /// The time the step starting at t ends: the next grid point, or an output time or the end
  /// time if one comes first (a target within tol() of a grid point snaps to that grid point).
  double next_stop(double t) const;
  /// True when t has reached the end time.
  bool finished(double t) const { return t >= end - tol(); }
  /// Index of the first output time not yet reached at time t (outputs.size() when none).
  std::size_t next_output(double t) const;
  /// True when output i is due at time t.
  bool output_due(std::size_t i, double t) const {
    return i < outputs.size() && outputs[i] <= t + tol();
  }
  /// Estimated number of steps from t to the end.
  long long steps_left(double t) const;
};

}  // namespace multizoom::run
