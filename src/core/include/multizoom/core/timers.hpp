#pragma once
/// Wall-clock accounting per phase of a run (gravity, I/O, ...), printed as a table at the end,
/// and the process's peak resident memory.
#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace multizoom {

/// Accumulates wall time per named phase, in first-use order.
class PhaseTimers {
 public:
  /// Adds seconds to a phase (created on first use).
  void add(const std::string& phase, double seconds);
  /// Seconds accumulated in a phase (0 if unknown).
  double seconds(const std::string& phase) const;
  /// All phases with their seconds, in first-use order.
  const std::vector<std::pair<std::string, double>>& phases() const { return phases_; }
  /// Table of phases with seconds and share of `total` seconds, plus the peak memory line.
  std::string table(double total) const;

 private:
  std::vector<std::pair<std::string, double>> phases_;
};

/// RAII scope that adds its lifetime to a phase of a PhaseTimers.
class ScopedPhase {
 public:
  /// Starts timing `phase` into `timers`.
  ScopedPhase(PhaseTimers& timers, std::string phase)
      : timers_(timers), phase_(std::move(phase)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedPhase();
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  PhaseTimers& timers_;
  std::string phase_;
  std::chrono::steady_clock::time_point start_;
};

/// Seconds since an arbitrary fixed origin (steady clock).
double wall_seconds();

/// Peak resident set size of this process in bytes (getrusage).
std::uint64_t peak_memory_bytes();

}  // namespace multizoom
