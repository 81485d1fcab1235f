#include "multizoom/run/stepping.hpp"

#include <algorithm>
#include <cmath>

namespace multizoom::run {

long long TimeGrid::grid_index(double t) const {
  return static_cast<long long>(std::floor((t - begin) / dt + 1e-9));
}

double TimeGrid::next_stop(double t) const {
  const long long k = grid_index(t);
  const double grid = begin + static_cast<double>(k + 1) * dt;
  double stop = grid;
  auto consider = [&](double target) {
    if (target <= t + tol()) return;  // already reached
    // A target within tol of a grid point is that grid point (keeps steps identical across runs).
    const long long kt = static_cast<long long>(std::llround((target - begin) / dt));
    const double snapped = std::abs(begin + static_cast<double>(kt) * dt - target) <= tol()
                               ? begin + static_cast<double>(kt) * dt
                               : target;
    if (snapped > t + tol()) stop = std::min(stop, snapped);
  };
  const std::size_t i = next_output(t);
  if (i < outputs.size()) consider(outputs[i]);
  consider(end);
  return stop;
}

std::size_t TimeGrid::next_output(double t) const {
  std::size_t i = 0;
  while (i < outputs.size() && outputs[i] <= t + tol()) ++i;
  return i;
}

long long TimeGrid::steps_left(double t) const {
  return std::max(0LL, static_cast<long long>(std::ceil((end - t) / dt - 1e-9)));
}

}  // namespace multizoom::run
