// multizoom: Tree-SPH with the multi-zoom method. Exit status: 0 success, 2 bad input, 1 failure.
#include <fmt/format.h>
#include <omp.h>

#include <cstdio>

#include "commands.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/version.hpp"

namespace multizoom::app {
void set_threads(long long n) {
  if (n > 0) omp_set_num_threads(static_cast<int>(n));
}
}  // namespace multizoom::app

int main(int argc, char** argv) {
  using namespace multizoom;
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
  reg(app::add_info);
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 2;
}
