#include <fmt/format.h>

#include <optional>

#include "commands.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/run/run.hpp"

namespace multizoom::app {

Action add_run(CLI::App& app) {
  struct Opts {
    std::string config, restart;
    std::vector<std::string> sets;
    long long threads = -1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("run", "Run a simulation from a YAML configuration");
  c->add_option("CONFIG", o->config,
                "configuration file (YAML); optional with --restart, which then uses the "
                "configuration stored in the checkpoint");
  c->add_option("--set", o->sets, "override a key: section.key=value (repeatable)");
  c->add_option("--restart", o->restart,
                "continue from a checkpoint file, or the newest checkpoint of an output folder");
  c->add_option("--threads", o->threads, "OpenMP threads (overrides the 'threads' key)")
      ->check(CLI::Range(1, 4096));
  return [o]() {
    if (o->config.empty() && o->restart.empty())
      throw InputError("run: give a configuration file, or --restart CHECKPOINT");
    std::optional<std::filesystem::path> ckpt;
    if (!o->restart.empty()) ckpt = io::resolve_checkpoint(o->restart);
    run::RunConfig cfg;
    if (!o->config.empty()) {
      cfg = run::load_run_config(o->config, o->sets);
    } else {
      io::RunState st;
      (void)io::read_checkpoint(*ckpt, st);
      const YAML::Node stored = YAML::Load(st.config_yaml);
      cfg = run::parse_run_config(stored, ckpt->string() + " (stored configuration)",
                                  std::filesystem::current_path(), o->sets);
    }
    set_threads(o->threads > 0 ? o->threads : cfg.threads);
    run::run(cfg, ckpt);
    return 0;
  };
}

}  // namespace multizoom::app
