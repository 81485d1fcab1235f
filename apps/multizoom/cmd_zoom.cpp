#include <cstdio>

#include "commands.hpp"
#include "multizoom/pipeline/pipeline.hpp"

namespace multizoom::app {

Action add_zoom(CLI::App& app) {
  struct Opts {
    std::string pipeline;
    long long threads = -1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "zoom",
      "Run nested zoom levels end to end (each level replays the boundary its parent records); "
      "a rerun skips finished levels and restarts an unfinished one from its newest checkpoint");
  c->add_option("PIPELINE", o->pipeline, "pipeline file (YAML): a `levels` list")->required();
  c->add_option("--threads", o->threads, "OpenMP threads of every level (overrides 'threads')")
      ->check(CLI::Range(1, 4096));
  return [o]() {
    const pipeline::Pipeline pl = pipeline::load_pipeline(o->pipeline);
    const auto summary = pipeline::run_pipeline(pl, o->threads);
    std::fputs(pipeline::summary_table(summary).c_str(), stdout);
    return 0;
  };
}

}  // namespace multizoom::app
