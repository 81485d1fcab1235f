#include <cstdio>

#include "commands.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::app {

Action add_info(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("info", "Summarise a snapshot, IC, checkpoint or boundary file");
  c->add_option("FILE", *file, "HDF5 file")->required();
  return [file]() {
    std::fputs(io::describe_file(*file).c_str(), stdout);
    return 0;
  };
}

}  // namespace multizoom::app
