#include "multizoom/core/timers.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

namespace multizoom {

void PhaseTimers::add(const std::string& phase, double s) {
  for (auto& [name, sec] : phases_) {
    if (name == phase) {
      sec += s;
      return;
    }
  }
  phases_.emplace_back(phase, s);
}

double PhaseTimers::seconds(const std::string& phase) const {
  for (const auto& [name, sec] : phases_)
    if (name == phase) return sec;
  return 0.0;
}

std::string PhaseTimers::table(double total) const {
  std::string out = fmt::format("{:<16} {:>12} {:>8}\n", "phase", "wall [s]", "share");
  double accounted = 0;
  for (const auto& [name, sec] : phases_) {
    out += fmt::format("{:<16} {:>12.3f} {:>7.1f}%\n", name, sec,
                       total > 0 ? 100.0 * sec / total : 0.0);
    accounted += sec;
  }
  const double rest = total - accounted;
  out += fmt::format("{:<16} {:>12.3f} {:>7.1f}%\n", "other", rest > 0 ? rest : 0.0,
                     total > 0 && rest > 0 ? 100.0 * rest / total : 0.0);
  out += fmt::format("{:<16} {:>12.3f}\n", "total", total);
  out += fmt::format("peak memory: {:.1f} MiB\n",
                     static_cast<double>(peak_memory_bytes()) / 1048576.0);
  return out;
}

ScopedPhase::~ScopedPhase() {
  const auto end = std::chrono::steady_clock::now();
  timers_.add(phase_, std::chrono::duration<double>(end - start_).count());
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::uint64_t peak_memory_bytes() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<std::uint64_t>(r.ru_maxrss) * 1024u;  // Linux reports kilobytes
}

}  // namespace multizoom
