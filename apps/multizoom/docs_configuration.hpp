#pragma once
// The generated block of docs/configuration.md: what `multizoom docs configuration` prints and
// what the unit test Schema.ConfigurationPageMatchesTheSchema compares with the page (one
// definition for both, so that the page, the command and the test cannot disagree).
#include <string>

#include "multizoom/config/schema.hpp"
#include "multizoom/run/run_config.hpp"

namespace multizoom::app {

/// The marker line that opens the generated block in docs/configuration.md.
inline constexpr const char* kConfigurationBegin =
    "<!-- BEGIN GENERATED: multizoom docs configuration -->";

/// The marker line that closes it.
inline constexpr const char* kConfigurationEnd = "<!-- END GENERATED -->";

/// The reference of every key of `multizoom run` (run::run_schema(), the registered modules'
/// sections included), as Markdown: the exact text between the two markers of the page. (The
/// `multizoom zoom` pipeline file is validated without a config::Schema, docs/pipeline.md, so it
/// has no block here.)
inline std::string configuration_reference() {
  return config::document(run::run_schema());
}

}  // namespace multizoom::app
