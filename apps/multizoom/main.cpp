// multizoom: Tree-SPH with the multi-zoom method. Exit status: 0 success, 2 bad input, 1 failure.
#include <fmt/format.h>
#include <omp.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>

#include "commands.hpp"
#include "multizoom/config/schema.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/memory.hpp"
#include "multizoom/core/version.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::app {
void set_threads(long long n) {
  if (n > 0) omp_set_num_threads(static_cast<int>(n));
}
}  // namespace multizoom::app

int main(int argc, char** argv) {
  using namespace multizoom;
  io::prepare_hdf5();
  keep_freed_memory();
  CLI::App app{"multizoom: Tree-SPH galaxy formation with the multi-zoom method"};
  app.require_subcommand(1);
  app.set_version_flag("--version", code_version());
  std::vector<std::pair<CLI::App*, app::Action>> actions;
  // Subcommands register in the order `--help` lists them.
  CLI::App* sub = nullptr;
  auto reg = [&](auto add) {
    const std::size_t before = app.get_subcommands({}).size();
    app::Action a = add(app);
    sub = app.get_subcommands({})[before];
    actions.emplace_back(sub, std::move(a));
  };
  reg(app::add_run);
  reg(app::add_accel);
  reg(app::add_ic);
  reg(app::add_zoom);
  reg(app::add_info);
  reg(app::add_docs);
  // CLI11 reports an unknown subcommand only as "A subcommand is required": name it instead.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    bool known = false;
    for (const CLI::App* s : app.get_subcommands({})) {
      names.push_back(s->get_name());
      known = known || s->check_name(argv[1]);
    }
    if (!known) {
      const std::string near = config::closest(argv[1], names);
      const std::string hint = near.empty() ? fmt::format("valid: {}", fmt::join(names, ", "))
                                            : fmt::format("did you mean '{}'?", near);
      std::fprintf(stderr,
                   "error: unknown subcommand '%s' (%s)\nRun with --help for more "
                   "information.\n",
                   argv[1], hint.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto& [cmd, action] : actions)
      if (cmd->parsed()) return action();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const RunError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const YAML::Exception& e) {
    // A configuration value that a component read without the schema's checks: still bad input.
    std::fprintf(stderr, "error: configuration (line %d, column %d): %s\n", e.mark.line + 1,
                 e.mark.column + 1, e.msg.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 2;
}
