#pragma once
/// The `record` and `replay` sections of a run: a parent records the boundary of a zoom region,
/// a child replays a recording (docs/multizoom.md).
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "multizoom/config/schema.hpp"

namespace multizoom::zoom {

/// Validated `record` section.
struct RecordParams {
  bool enabled = false;            ///< record (the section has a size)
  std::array<double, 3> center{};  ///< region centre
  double size = 0;                 ///< region side
  int grid = 0;                    ///< tidal nodes per side (0: from the mean particle spacing)
  std::int64_t flush_steps = 64;   ///< steps per boundary file (also flushed at checkpoints)
  double flush_mib = 64;           ///< ... or fewer, once the pending records hold this many MiB
  double ghost_margin = 1.0;       ///< ghosts: gas within margin * H of the region
  double source_shell = 2.0;       ///< near sources: within this many grid spacings (0: off)
};

/// How the tidal field is read between records.
enum class TimeInterpolation {
  None,    ///< the latest record at or before t (the paper)
  Linear,  ///< linear between the records around t
};

/// Validated `replay` section.
struct ReplayParams {
  bool enabled = false;       ///< replay (the section has a dir)
  std::filesystem::path dir;  ///< folder of the parent's boundary files (absolute)
  int refine = 8;             ///< children per parent particle (1, 8, 27, ...)
  TimeInterpolation interpolation = TimeInterpolation::Linear;  ///< tidal field in time
  bool cubic = false;                  ///< cubic (else cloud-in-cell) interpolation in space
  double inflow_dispersion = 1.0;      ///< virial fraction of the inflow clumps' dispersion
  bool source_child_softening = true;  ///< near sources with the child's softening (else parent's)
  bool split_sources = true;           ///< near sources split by refine like the ghosts
  double outflow_margin = 0.25;  ///< gas is removed beyond this many H outside (0: at the face)
  std::uint64_t seed = 1;        ///< seed of the splitting
};

/// The `record` section of the configuration schema.
config::Section record_schema();
/// The `replay` section of the configuration schema.
config::Section replay_schema();

/// Reads a validated `record` section. Throws InputError naming the key.
RecordParams parse_record(const YAML::Node& s, const std::string& origin);
/// Reads a validated `replay` section; a relative dir is resolved against `base_dir`.
ReplayParams parse_replay(const YAML::Node& s, const std::string& origin,
                          const std::filesystem::path& base_dir);

}  // namespace multizoom::zoom
