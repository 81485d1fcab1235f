#pragma once
/// The configuration of `multizoom run`: the schema of every section a run reads, and the typed,
/// validated result. Relative paths are resolved against the configuration file's folder.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/units.hpp"
#include "multizoom/cosmology/params.hpp"
#include "multizoom/gravity/gravity.hpp"
#include "multizoom/sph/hydro.hpp"
#include "multizoom/zoom/params.hpp"

namespace multizoom::run {

/// Validated configuration of a run.
struct RunConfig {
  std::string origin;                        ///< configuration file name, for messages
  std::filesystem::path ics_file;            ///< initial conditions (absolute)
  std::optional<std::array<double, 3>> box;  ///< box.size, if given (else the IC header's)
  bool periodic = false;                     ///< box.periodic
  Units units;                               ///< unit system
  double t_begin = 0.0;                      ///< time.begin
  double t_end = 0.0;                        ///< time.end
  double dt = 0.0;                           ///< time.dt (fixed step, or the largest one)
  double courant = 0.0;                      ///< time.courant (0: fixed steps)
  double dt_min = 0.0;                       ///< time.dt_min (adaptive steps below it: error)
  std::filesystem::path ghosts_file;         ///< ghosts.file (absolute; empty: no ghosts)
  std::filesystem::path out_dir;             ///< output.dir (absolute)
  std::vector<double> out_times;             ///< output.times, sorted ascending
  std::int64_t timeline_every = 1;           ///< output.timeline_every (steps)
  gravity::Params gravity;                   ///< gravity section
  sph::HydroParams hydro;                    ///< hydro section
  cosmology::Params cosmology;               ///< cosmology section (comoving when enabled)
  zoom::RecordParams record;                 ///< record section (a zoom region's boundary)
  zoom::ReplayParams replay;                 ///< replay section (a parent's recording)
  std::int64_t checkpoint_every = 1000;      ///< checkpoint.every_steps (0: only at the end)
  double checkpoint_seconds = 0.0;           ///< checkpoint.every_seconds (0: off)
  std::int64_t checkpoint_keep = 2;          ///< checkpoint.keep (newest kept)
  std::int64_t threads = 0;                  ///< threads (0: OpenMP default)
  double energy_warning = 0.01;  ///< diagnostics.energy_warning (relative drift; 0: off)
  YAML::Node used;               ///< the complete configuration actually used
};

/// The schema of every section `multizoom run` accepts.
config::Schema run_schema();

/// A step must advance the time by at least this fraction of the largest |time| of the run.
inline constexpr double kMinStepFraction = 1e-10;
/// The most steps a run may take (2^40, beyond any real run; step counts stay exact in doubles).
inline constexpr double kMaxSteps = 1099511627776.0;

/// Refuses time grids that never end: non-finite values, steps that t + dt rounds away
/// (kMinStepFraction) and more than kMaxSteps steps. Throws InputError naming time.dt.
void check_time_grid(double t_begin, double t_end, double dt, const std::string& origin);

/// The schema `multizoom accel` validates against: the run schema with nothing required (it reads
/// only the gravity, box and units sections).
config::Schema accel_schema();

/// Reads a validated `units` section: the cgs unit system (all three keys) or G alone (default 1).
/// Throws InputError on an incomplete or contradictory section.
Units parse_units(const YAML::Node& units, const std::string& origin);

/// Loads, validates and parses a run configuration; `overrides` are `section.key=value` strings.
/// Throws InputError naming the file and key.
RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides);

/// Same from an already loaded YAML tree (e.g. the one stored in a checkpoint); `base_dir` resolves
/// relative paths.
RunConfig parse_run_config(const YAML::Node& root, const std::string& origin,
                           const std::filesystem::path& base_dir,
                           const std::vector<std::string>& overrides);

}  // namespace multizoom::run
