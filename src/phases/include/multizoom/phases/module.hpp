#pragma once
/// The `phases` module: the warm and cold gas phases of the multiphase model (paper section
/// 2.3). Warm gas (Phase 0) whose temperature falls to phases.cold_temperature_K becomes cold
/// (Phase 1): it leaves SPH and keeps its mass, momentum, metals and internal energy; cold gas
/// heated above the threshold becomes warm and re-enters SPH. Cold particles carry the kernel
/// density of the cold phase (Density, SmoothingLength). The module is also the multiphase
/// model's bookkeeping, present whenever any physics section is on (or the ICs hold cold gas):
/// the timeline columns M_warm, M_cold, M_star and the energy columns of the models that are
/// off (zero), the phase masses on the progress line, Temperature at each snapshot.
/// docs/phases.md.
#include <yaml-cpp/yaml.h>

#include <memory>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::phases {

/// Validated parameters of the `phases` section.
struct Params {
  bool enabled = false;           ///< phases.enabled
  double cold_temperature = 1e4;  ///< phases.cold_temperature_K: at or below it warm gas turns cold
};

/// The `phases` section.
config::Schema schema();

/// Reads a validated `phases` section (absent: disabled).
Params parse(const YAML::Node& section);

/// The sections whose models make up the multiphase physics (any of them on brings in the
/// bookkeeping), with the energy column each one adds.
struct Model {
  const char* section;  ///< YAML section
  const char* column;   ///< its energy column ("" when none)
};
/// The multiphase models, in registry order.
inline constexpr Model kModels[] = {{"cooling", "E_radiated"},
                                    {"reionization", "E_reion"},
                                    {"sticky", "E_sticky"},
                                    {"phases", ""},
                                    {"feedback", "E_feedback"}};

/// The module when phases.enabled, when any multiphase model is on, or when the particles hold
/// cold gas; else null.
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::phases
