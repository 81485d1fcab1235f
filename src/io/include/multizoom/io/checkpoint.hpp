#pragma once
/// Checkpoints: the complete state of a run in full precision (HDF5), so that a restarted run ends
/// bit for bit where an unbroken one would. Written atomically.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "multizoom/core/module_state.hpp"
#include "multizoom/core/particles.hpp"

namespace multizoom::io {

/// Scalars of the run state besides the particles.
struct RunState {
  std::uint64_t step = 0;         ///< steps completed
  double time = 0.0;              ///< current simulation time
  std::uint64_t next_output = 0;  ///< index into the sorted output times of the next snapshot
  double wall_s = 0.0;            ///< wall seconds spent so far (for timeline continuity)
  std::int64_t threads = 1;       ///< OpenMP threads of the run (bit-for-bit needs the same count)
  double step_limit =
      INFINITY;             ///< adaptive step limit from the last force computation (inf: none)
  std::string config_yaml;  ///< the configuration used, as YAML text
  /// Named counters of the driver that keep state across steps (energy budgets), restored as
  /// they were.
  std::vector<std::pair<std::string, double>> counters;
  std::uint64_t next_id = 0;  ///< the run's ID allocator (State/NextID)
  /// Each module's typed state (/Modules/<name>). Checkpoints of versions before the module seam
  /// kept the zoom's as counters zoom_*: read into module "zoom" (and next_id).
  std::vector<ModuleState> modules;
};

/// Writes a checkpoint file (FILE.tmp, then rename): the state, the particles (/Particles) and the
/// SPH ghosts (/Ghosts, when there are any). Throws RunError.
void write_checkpoint(const std::filesystem::path& file, const Particles& p, const RunState& s,
                      const Particles& ghosts = Particles{});

/// Reads a checkpoint file written by write_checkpoint; the ghosts into `ghosts` when given (empty
/// when the file has none). Throws InputError naming file and dataset.
Particles read_checkpoint(const std::filesystem::path& file, RunState& s,
                          Particles* ghosts = nullptr);

/// File name of the checkpoint after `step` steps: checkpoint_STEP.hdf5 (zero-padded to 10).
std::string checkpoint_name(std::uint64_t step);

/// Resolves a --restart argument: a checkpoint file, or a directory (an output dir or its
/// checkpoints/ folder) whose newest checkpoint is returned. Throws InputError if none.
std::filesystem::path resolve_checkpoint(const std::filesystem::path& arg);

}  // namespace multizoom::io
