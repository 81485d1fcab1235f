#include <fmt/format.h>

#include "commands.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/gravity/tree.hpp"
#include "multizoom/io/snapshot.hpp"
#include "multizoom/run/run_config.hpp"

namespace multizoom::app {

Action add_accel(CLI::App& app) {
  struct Opts {
    std::string config, snapshot, output;
    std::vector<std::string> sets;
    bool direct = false;
    long long threads = -1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "accel", "Compute the acceleration and potential of every particle of a snapshot");
  c->add_option("CONFIG", o->config, "configuration (its gravity, box and units sections are used)")
      ->required();
  c->add_option("--snapshot", o->snapshot, "input snapshot or IC file (HDF5)")->required();
  c->add_option("--output", o->output,
                "output file (HDF5): PartTypeN/{ParticleIDs,Acceleration,"
                "Potential}")
      ->required();
  c->add_flag(
      "--direct", o->direct,
      "direct summation (the reference; with the Ewald correction when periodic) instead of "
      "the configured gravity.method");
  c->add_option("--set", o->sets, "override a key: section.key=value (repeatable)");
  c->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  return [o]() {
    const YAML::Node root = config::load_file(o->config);
    const YAML::Node used = config::validate(run::accel_schema(), root, o->config, o->sets);
    const Units units = run::parse_units(used["units"], o->config);
    gravity::Params gp = gravity::parse(used["gravity"], units.G, o->config);
    if (!gp.enabled)
      throw InputError(fmt::format("{}: gravity.enabled is false: nothing to compute", o->config));
    const bool periodic = used["box"]["periodic"].as<bool>();
    if (o->threads > 0)
      set_threads(o->threads);
    else
      set_threads(used["threads"].as<long long>());
    io::Snapshot snap = io::read_snapshot(o->snapshot);
    if (periodic) {
      std::array<double, 3> box = snap.info.box;
      if (used["box"]["size"]) {
        const YAML::Node b = used["box"]["size"];
        box = b.IsSequence()
                  ? std::array<double, 3>{b[0].as<double>(), b[1].as<double>(), b[2].as<double>()}
                  : std::array<double, 3>{b.as<double>(), b.as<double>(), b.as<double>()};
      }
      if (!(box[0] > 0) || box[0] != box[1] || box[1] != box[2])
        throw InputError(
            fmt::format("{}: box.periodic: periodic gravity needs a cubic box (box.size "
                        "or /Header/BoxSize of {}), got [{}, {}, {}]",
                        o->config, o->snapshot, box[0], box[1], box[2]));
      io::check_inside_box(snap.particles, box, o->snapshot);
      gp.box = box[0];
      snap.info.box = box;  // the box actually used is the one recorded
    }
    if (o->direct) gp.method = "direct";
    auto solver = gravity::make_solver(gp);
    const double t0 = wall_seconds();
    gravity::compute_self_gravity(*solver, snap.particles);
    const double t1 = wall_seconds();
    io::WriteInfo w;
    w.time = snap.info.time;
    w.redshift = snap.info.redshift;
    w.box = snap.info.box;
    w.units = units;
    w.numbers = {{"Softening", gp.softening}};
    w.strings = {{"GravitySolver", solver->name()},
                 {"SofteningKernel", gp.spline ? "spline" : "plummer"}};
    io::write_accelerations(o->output, snap.particles, w);
    const double n = static_cast<double>(snap.particles.size());
    std::fprintf(stderr, "accel: %zu particles by %s%s in %.3f s (%.3g particles/s)\n",
                 snap.particles.size(), solver->name().c_str(), periodic ? " + Ewald" : "", t1 - t0,
                 t1 > t0 ? n / (t1 - t0) : 0.0);
    if (const auto* tree = dynamic_cast<const gravity::TreeSolver*>(solver.get())) {
      const auto& st = tree->stats();
      std::fprintf(stderr,
                   "accel: tree build %.3f s, walk %.3f s; %llu nodes, %llu groups; per particle "
                   "%.0f node and %.0f particle interactions\n",
                   st.build_s, st.walk_s, static_cast<unsigned long long>(st.nodes),
                   static_cast<unsigned long long>(st.groups),
                   static_cast<double>(st.cell_interactions) / n,
                   static_cast<double>(st.particle_interactions) / n);
    }
    return 0;
  };
}

}  // namespace multizoom::app
