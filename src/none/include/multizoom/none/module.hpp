#pragma once
/// The template of a run-time module: every verb of module::Module, overridden to do nothing,
/// with what each would do. Copy this folder to src/<name>/, rename `none`, fill in the verbs
/// you need (delete the others: the defaults do nothing), and add MULTIZOOM_MODULE(<name>) to
/// src/run/modules.def. Nothing else in the code changes (docs/step.md).
#include <yaml-cpp/yaml.h>

#include <memory>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::none {

/// Validated parameters of the `none` section.
struct Params {
  bool enabled = false;  ///< none.enabled
};

/// The module's configuration section(s).
config::Schema schema();

/// Reads a validated `none` section. Throws InputError naming the key.
Params parse(const YAML::Node& section, const std::string& origin);

/// The module when enabled in the validated tree `used` (else null).
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::none
