#pragma once
/// `multizoom zoom PIPELINE.yaml`: nested zoom levels run one after the other (the paper's
/// section 2.2). Level k records the region that level k + 1 replays: the pipeline adds the
/// `record` section to level k's configuration and the `replay` section to level k + 1's, gives
/// level k + 1 its ICs (split from level k's, or a file), its softening and step (the parent's
/// times softening_ratio and dt_ratio) and the parent's box and times, writes every generated
/// configuration into its level's output folder (zoom_level.yaml), and marks a finished level
/// with zoom_level_done so that a rerun skips it; an unfinished level restarts from its newest
/// checkpoint. Layout and keys: docs/pipeline.md.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "multizoom/run/run_config.hpp"

namespace multizoom::pipeline {

/// Where a level's initial conditions come from.
enum class IcSource {
  Config,      ///< the level's own ics.file (level 1)
  FromParent,  ///< the parent's ICs inside the region, split by refine
  File,        ///< a file named in the pipeline
};

/// One validated entry of `levels`.
struct Level {
  std::filesystem::path config;           ///< the level's run configuration (absolute)
  std::array<double, 3> center{};         ///< region centre (levels after the first)
  double size = 0;                        ///< region side (levels after the first)
  int refine = 8;                         ///< mass refinement against the parent
  IcSource ics = IcSource::Config;        ///< ICs
  std::filesystem::path ics_file;         ///< ics: FILE (absolute)
  std::optional<double> softening_ratio;  ///< given ratio (default 0.5)
  std::optional<double> dt_ratio;         ///< given ratio (default 0.5)
  YAML::Node replay;                      ///< extra keys of this level's replay section
  YAML::Node record;                      ///< extra keys of the parent's record section
  std::vector<std::string> sets;          ///< `section.key=value` overrides of this level
};

/// A validated pipeline file.
struct Pipeline {
  std::filesystem::path file;  ///< the pipeline file
  std::vector<Level> levels;   ///< in run order
};

/// Reads and validates a pipeline file (keys of every level; region, refine and ics only after
/// the first level; each region inside the previous one). Throws InputError naming file and key.
Pipeline load_pipeline(const std::filesystem::path& file);

/// The run configuration of level k (0-based) as the pipeline generates it, from the configuration
/// of level k - 1 (`parent`, null for the first) and whether a level follows (it then records).
/// Throws InputError naming the level's file and key.
run::RunConfig level_config(const Pipeline& pl, std::size_t k, const run::RunConfig* parent);

/// The default of softening_ratio and dt_ratio: the paper halves both at each level.
inline constexpr double kDefaultRatio = 0.5;

/// What one level did (read back from zoom_level_done for a level finished earlier).
struct LevelSummary {
  std::filesystem::path out_dir;             ///< output folder
  double particles_start = 0;                ///< particles after the ICs (inside the region)
  double particles_end = 0;                  ///< particles at the end
  double inflow_mass = 0, outflow_mass = 0;  ///< zoom.csv totals (0 without a replay)
  double wall_s = 0;   ///< wall time of the invocation that finished the level
  std::string status;  ///< "ran", "resumed" (from a checkpoint) or "done earlier"
};

/// Runs the levels in order (threads > 0 overrides every level's `threads`) and returns their
/// summaries. Throws InputError (bad input) or RunError.
std::vector<LevelSummary> run_pipeline(const Pipeline& pl, long long threads);

/// The summary table printed at the end of `multizoom zoom`.
std::string summary_table(const std::vector<LevelSummary>& s);

}  // namespace multizoom::pipeline
