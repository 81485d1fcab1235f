#pragma once
// Subcommands of the multizoom executable. Each registers its options on the CLI11 app and returns
// the function that runs it.
#include <CLI/CLI.hpp>
#include <functional>

namespace multizoom::app {

using Action = std::function<int()>;

Action add_run(CLI::App& app);
Action add_accel(CLI::App& app);
Action add_ic(CLI::App& app);
Action add_info(CLI::App& app);
Action add_zoom(CLI::App& app);
/// `multizoom docs configuration`: prints the generated block of docs/configuration.md.
Action add_docs(CLI::App& app);

// Sets the OpenMP thread count (0: leave OpenMP's default).
void set_threads(long long n);

}  // namespace multizoom::app
