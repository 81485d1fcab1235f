#pragma once
/// The progress line on stderr: step, time, steps per second and ETA. On a terminal it is one line
/// rewritten in place; otherwise plain lines at a modest rate (every 10% of the run or 30 s).
#include <cstdint>
#include <functional>
#include <string>

namespace multizoom::run {

/// Progress reporter for a run of about `total_steps` steps.
class Progress {
 public:
  /// Starts reporting; `total_steps` is the expected number of steps of this invocation.
  /// `extra` (optional) gives text appended to each line (the modules' phase masses).
  explicit Progress(long long total_steps, std::function<std::string()> extra = {});
  /// Reports that `step` steps are done at simulation time `time`.
  void update(std::uint64_t step, double time);
  /// Ends the line (on a terminal) and prints the final state.
  void finish(std::uint64_t step, double time);

 private:
  void print(std::uint64_t step, double time, bool final);
  long long total_;
  std::function<std::string()> extra_;
  long long done_ = 0;
  bool tty_;
  double start_;
  double last_print_;
  long long next_plain_ = 0;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace multizoom::run
