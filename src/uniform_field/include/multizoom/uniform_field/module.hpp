#pragma once
/// A uniform external gravitational field: every particle gets the same acceleration g
/// (uniform_field.acceleration), as in a Rayleigh-Taylor set-up or a falling test body. The
/// field's potential is -g . x; the work it has done since the start, W = sum_i m_i g . (x_i -
/// x_i,0) counted through the timeline column W_uniform_field, is the energy it added, so that
/// E_total - W_uniform_field stays constant in an isolated run. The first module written on the
/// seam: it touches nothing outside this folder and one line of src/run/modules.def.
#include <yaml-cpp/yaml.h>

#include <array>
#include <memory>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::uniform_field {

/// Validated parameters of the `uniform_field` section.
struct Params {
  bool enabled = false;                  ///< uniform_field.enabled
  std::array<double, 3> acceleration{};  ///< g in internal units
};

/// The `uniform_field` section.
config::Schema schema();

/// Reads a validated `uniform_field` section.
Params parse(const YAML::Node& section);

/// The module when uniform_field.enabled (else null). Throws InputError in periodic boxes (the
/// potential -g . x is not periodic).
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::uniform_field
