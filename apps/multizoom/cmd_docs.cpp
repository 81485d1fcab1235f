#include <cstdio>

#include "commands.hpp"
#include "docs_configuration.hpp"

namespace multizoom::app {

Action add_docs(CLI::App& app) {
  CLI::App* c = app.add_subcommand("docs", "Print documentation generated from the code");
  c->require_subcommand(1);
  CLI::App* conf = c->add_subcommand(
      "configuration",
      "Print the reference of every `multizoom run` key (Markdown; the generated block of "
      "docs/configuration.md, rewritten by scripts/gen-config-docs)");
  return [conf]() {
    if (!conf->parsed()) return 2;  // unreachable: CLI11 requires the topic
    std::fputs(configuration_reference().c_str(), stdout);
    return 0;
  };
}

}  // namespace multizoom::app
