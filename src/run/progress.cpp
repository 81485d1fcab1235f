#include "multizoom/run/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "multizoom/core/timers.hpp"

namespace multizoom::run {

Progress::Progress(long long total_steps, std::function<std::string()> extra)
    : total_(std::max(1LL, total_steps)),
      extra_(std::move(extra)),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(wall_seconds()),
      last_print_(start_) {
  next_plain_ = std::max(1LL, total_ / 10);
}

void Progress::update(std::uint64_t step, double time) {
  ++done_;
  const double now = wall_seconds();
  if (tty_) {
    if (now - last_print_ >= 0.25) print(step, time, false);
  } else if (done_ >= next_plain_ || now - last_print_ >= 30.0) {
    print(step, time, false);
    next_plain_ = done_ + std::max(1LL, total_ / 10);
  }
}

void Progress::finish(std::uint64_t step, double time) {
  // Plain output already ends with the last step's line; a terminal line is finished off.
  if (tty_ || step != last_step_) print(step, time, true);
}

void Progress::print(std::uint64_t step, double time, bool final) {
  last_step_ = step;
  const double now = wall_seconds();
  last_print_ = now;
  const double el = now - start_;
  const double rate = el > 0 ? static_cast<double>(done_) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(std::max(0LL, total_ - done_)) / rate : 0.0;
  std::string line = fmt::format("step {:>8}  time {:<12.6g} {:>9.1f} steps/s  ETA {:>7.1f} s",
                                 step, time, rate, final ? 0.0 : eta);
  if (extra_) {
    const std::string e = extra_();
    if (!e.empty()) line += fmt::format("  {}", e);
  }
  if (tty_)
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace multizoom::run
