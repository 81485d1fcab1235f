#pragma once
/// Constant heating of the gas: du/dt = constant_heating.rate (internal units of specific energy
/// per time) on every gas particle, applied as a source term over each step, du = rate (t1 - t0),
/// and the energy it injected, E_heating = sum_i m_i rate (t1 - t0), accumulated into the
/// timeline column E_heating and the checkpoint. An example of the seam's source-term verb, with
/// the analytic answer u(t) = u(0) + rate t when nothing else changes u.
#include <yaml-cpp/yaml.h>

#include <memory>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::constant_heating {

/// Validated parameters of the `constant_heating` section.
struct Params {
  bool enabled = false;  ///< constant_heating.enabled
  double rate = 0.0;     ///< du/dt per unit mass (internal units)
};

/// The `constant_heating` section.
config::Schema schema();

/// Reads a validated `constant_heating` section.
Params parse(const YAML::Node& section);

/// The module when constant_heating.enabled (else null). Throws InputError in comoving runs.
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::constant_heating
