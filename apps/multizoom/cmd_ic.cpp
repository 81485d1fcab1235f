#include <fmt/format.h>

#include <filesystem>

#include "commands.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/ics/plummer.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::app {

namespace {

config::Schema plummer_file_schema() {
  config::Schema s;
  config::Key out;
  out.name = "file";
  out.kind = config::Kind::String;
  out.help = "IC file to write (relative to the configuration file)";
  s.add({"output", {out}});
  config::Key g;
  g.name = "G";
  g.kind = config::Kind::Double;
  g.dflt = "1.0";
  g.min = 0;
  g.min_exclusive = true;
  g.help = "Newton's constant in internal units";
  s.add({"units", {g}});
  s.add(ics::plummer_schema());
  return s;
}

}  // namespace

Action add_ic(CLI::App& app) {
  struct Opts {
    std::string kind, config;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("ic", "Make initial conditions");
  c->add_option("KIND", o->kind, "kind of initial conditions: plummer")
      ->required()
      ->check(CLI::IsMember({"plummer"}));
  c->add_option("CONFIG", o->config, "configuration file (YAML)")->required();
  c->add_option("--set", o->sets, "override a key: section.key=value (repeatable)");
  return [o]() {
    const YAML::Node root = config::load_file(o->config);
    const YAML::Node used = config::validate(plummer_file_schema(), root, o->config, o->sets);
    ics::PlummerParams p;
    const YAML::Node pl = used["plummer"];
    p.n = pl["n"].as<std::uint64_t>();
    p.mass = pl["mass"].as<double>();
    p.scale_radius = pl["scale_radius"].as<double>();
    p.truncation = pl["truncation"].as<double>();
    p.seed = pl["seed"].as<std::uint64_t>();
    p.G = used["units"]["G"].as<double>();
    std::filesystem::path out(used["output"]["file"].as<std::string>());
    if (out.is_relative()) out = std::filesystem::absolute(o->config).parent_path() / out;
    const Particles parts = ics::make_plummer(p);
    io::WriteInfo w;
    w.units = Units::idealised(p.G);
    w.with_gravity = false;
    w.numbers = {{"PlummerScaleRadius", p.scale_radius}, {"PlummerMass", p.mass}};
    io::write_snapshot(out, parts, w);
    std::fprintf(stderr, "ic plummer: %llu particles written to %s\n",
                 static_cast<unsigned long long>(p.n), out.string().c_str());
    return 0;
  };
}

}  // namespace multizoom::app
