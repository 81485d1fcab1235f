#pragma once
/// The registry of run-time modules (src/run/modules.def): their configuration sections, and the
/// list of enabled modules built once from the validated configuration.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::run {

/// The registered modules' names, in registry order.
std::vector<std::string> module_names();

/// Every registered module's sections (added to the run schema).
config::Schema module_schema();

/// The sections recorded in the used configuration only when the configuration gives them (every
/// module's but the zoom's `record` and `replay`, which runs have always recorded: the pipeline's
/// fingerprints and the boundary files' parent identity hash that text, so a module registered
/// later must not change it for runs that do not use it).
std::vector<std::string> quiet_sections();

/// The enabled modules, in registry order, from the validated configuration `used`, the frame
/// and the initial particles (a module none of whose sections `used` holds is off). Throws
/// InputError naming the section and key.
module::ModuleList make_modules(const YAML::Node& used, const module::Frame& frame,
                                const Particles& p);

}  // namespace multizoom::run
