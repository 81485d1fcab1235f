#pragma once
/// `multizoom run`: kick-drift-kick leapfrog with a fixed step, snapshots exactly at the output
/// times, timeline.csv, checkpoints and restart.
#include <filesystem>
#include <optional>

#include "multizoom/core/particles.hpp"
#include "multizoom/run/run_config.hpp"

namespace multizoom::run {

/// Reads and validates the initial conditions of a run and returns the particles with the box the
/// run uses (box.size, else the IC header's BoxSize; zero for an isolated run without one).
/// Throws InputError naming the file.
Particles load_initial_conditions(const RunConfig& c, std::array<double, 3>& box);

/// Runs from the initial conditions, or from `restart` (a resolved checkpoint file). Writes into
/// c.out_dir: used_parameters.yaml, timeline.csv, snapshot_NNNN.hdf5, checkpoints/. Returns the
/// number of steps taken by this invocation. Takes the output folder's lock (OutputLock) unless
/// `output_locked` says that the caller holds it. Stops with RunError, naming the step, particle
/// and field, when the state becomes non-finite. Throws InputError (bad input) or RunError.
long long run(const RunConfig& c, const std::optional<std::filesystem::path>& restart,
              bool output_locked = false);

}  // namespace multizoom::run
