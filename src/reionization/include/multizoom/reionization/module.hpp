#pragma once
/// The `reionization` module (paper section 4.2): in comoving runs, cold gas (Phase 1) is heated
/// at the constant rate reionization.heating_erg_per_g_s while z_end < z < z_start, until it
/// turns warm (the phases module moves it to the warm phase once its temperature exceeds
/// phases.cold_temperature_K). The energy given, in the run's variables, is accumulated into the
/// timeline column E_reion. docs/phases.md#reionization-heating.
#include <yaml-cpp/yaml.h>

#include <memory>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::reionization {

/// Validated parameters of the `reionization` section.
struct Params {
  bool enabled = false;   ///< reionization.enabled
  double z_start = 15.0;  ///< heating starts (redshift)
  double z_end = 6.0;     ///< heating ends (redshift)
  double heating = 7e-5;  ///< heating_erg_per_g_s: du/dt of cold gas [erg / g / s]
};

/// The `reionization` section.
config::Schema schema();

/// Reads a validated `reionization` section (absent: disabled).
Params parse(const YAML::Node& section);

/// The module when reionization.enabled (else null). InputError naming the key when the run is
/// not comoving, the units are not physical, or z_end >= z_start.
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::reionization
