#pragma once
/// timeline.csv: one row per sampled step with energies and momenta of the whole system.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "multizoom/core/particles.hpp"

namespace multizoom::run {

/// Writer of timeline.csv (columns step,time,dt,E_kin,E_pot,E_therm,E_total,p_x,p_y,p_z,wall_s,
/// sum_m_abs_v,E_clamp, then the modules' columns; E_clamp: the thermal energy created since the
/// start by clamping negative internal energies at zero). Values are printed with 17 significant
/// digits (round-trip exact).
class Timeline {
 public:
  /// Opens `file` fresh, or, when `restart_step` >= 0, keeps the rows of steps <= restart_step of
  /// an existing file and appends after them. Throws RunError.
  /// `extra`: the modules' column names, after E_clamp.
  Timeline(const std::filesystem::path& file, long long restart_step,
           const std::vector<std::string>& extra = {});
  ~Timeline();
  Timeline(const Timeline&) = delete;
  Timeline& operator=(const Timeline&) = delete;
  /// Appends one row.
  void row(std::uint64_t step, double time, double dt, const Diagnostics& d, double wall_s,
           double e_clamp, std::span<const double> extra = {});
  /// Flushes buffered rows to disk; throws RunError (with the system's error text) on failure.
  void flush();

 private:
  std::filesystem::path file_;
  std::FILE* f_ = nullptr;
  std::size_t extra_ = 0;  // module columns
};

}  // namespace multizoom::run
