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

/// The enabled modules, in registry order, from the validated configuration `used`, the frame
/// and the initial particles. Throws InputError naming the section and key.
module::ModuleList make_modules(const YAML::Node& used, const module::Frame& frame,
                                const Particles& p);

}  // namespace multizoom::run
