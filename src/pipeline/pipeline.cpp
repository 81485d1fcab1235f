// Running the levels of a pipeline: configurations, ICs, done markers, restarts and the summary.
#include "multizoom/pipeline/pipeline.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/output_lock.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/io/snapshot.hpp"
#include "multizoom/pipeline/child_ics.hpp"
#include "multizoom/run/run.hpp"

namespace multizoom::pipeline {

namespace {

namespace fs = std::filesystem;

constexpr const char* kDone = "zoom_level_done";
constexpr const char* kLevelYaml = "zoom_level.yaml";

// FNV-1a: a stable fingerprint of a level's generated configuration.
std::string fingerprint(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter em;
  em << n;
  return em.c_str();
}

bool has_checkpoint(const fs::path& out) {
  std::error_code ec;
  const fs::path dir = out / "checkpoints";
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.starts_with("checkpoint_") && f.ends_with(".hdf5")) return true;
  }
  return false;
}

// Particles at the start and end, and the flow totals, from zoom.csv (false when there is none).
bool read_zoom_csv(const fs::path& file, LevelSummary& s) {
  std::ifstream in(file);
  if (!in) return false;
  std::string line, first, last;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) (first.empty() ? first : last) = line;
  if (last.empty()) last = first;
  if (first.empty()) return false;
  auto fields = [](const std::string& l) {
    std::vector<double> v;
    std::stringstream ss(l);
    std::string f;
    while (std::getline(ss, f, ',')) v.push_back(std::strtod(f.c_str(), nullptr));
    return v;
  };
  // step,time,particles,inserted,removed,ghosts,recorded_inflow,in_n_total,in_mass_total,
  // out_n_total,out_mass_total
  const auto a = fields(first), b = fields(last);
  if (a.size() < 11 || b.size() < 11) return false;
  s.particles_start = a[2] - a[3] + a[4];
  s.particles_end = b[2];
  s.inflow_mass = b[8];
  s.outflow_mass = b[10];
  return true;
}

void write_done(const fs::path& out, const std::string& print, const LevelSummary& s) {
  YAML::Node n;
  n["config_fingerprint"] = print;
  n["particles_start"] = s.particles_start;
  n["particles_end"] = s.particles_end;
  n["inflow_mass"] = s.inflow_mass;
  n["outflow_mass"] = s.outflow_mass;
  n["wall_s"] = s.wall_s;
  n["status"] = s.status;
  config::write_yaml(n, out / kDone);
}

// Writes the ICs of a from_parent level.
void make_from_parent(const run::RunConfig& P, const run::RunConfig& C, const Level& L,
                      const fs::path& file) {
  std::array<double, 3> box{};
  Particles parent = run::load_initial_conditions(P, box);
  ChildIcParams prm;
  prm.refine = L.refine;
  prm.region = zoom::Region::centred(L.center, L.size);
  if (P.periodic) prm.box = box;
  prm.density = P.hydro.density;
  prm.G = P.units.G;
  prm.seed = C.replay.seed;
  ChildIcStats st;
  const Particles child = make_child_ics(parent, prm, &st);
  if (child.size() == 0)
    throw InputError(fmt::format("{}: no particle of the parent's ICs {} lies in the region",
                                 L.config.string(), P.ics_file.string()));
  io::WriteInfo info;
  info.time = P.t_begin;
  info.box = box;
  info.units = P.units;
  info.with_gravity = false;
  info.numbers = {{"ZoomRefine", static_cast<double>(L.refine)}, {"ZoomRegionSize", L.size}};
  info.strings = {{"ZoomParentIcs", P.ics_file.string()}};
  io::write_snapshot(file, child, info);
  std::fprintf(stderr, "zoom: %zu parent particles split by %d into %zu in the region: %s%s\n",
               st.parents, L.refine, st.children, file.c_str(),
               st.densities_computed ? " (parent gas densities computed)" : "");
}

}  // namespace

std::vector<LevelSummary> run_pipeline(const Pipeline& pl, long long threads) {
  // Every configuration first, so that bad input stops the pipeline before anything runs.
  std::vector<run::RunConfig> cfg;
  for (std::size_t k = 0; k < pl.levels.size(); ++k) {
    cfg.push_back(level_config(pl, k, k ? &cfg[k - 1] : nullptr));
    for (std::size_t j = 0; j < k; ++j)
      if (fs::weakly_canonical(cfg[j].out_dir) == fs::weakly_canonical(cfg[k].out_dir))
        throw InputError(fmt::format("{}: levels[{}] and levels[{}] have the same output.dir {}",
                                     pl.file.string(), j, k, cfg[k].out_dir.string()));
  }
  std::vector<LevelSummary> out;
  bool rerun_rest = false;
  for (std::size_t k = 0; k < cfg.size(); ++k) {
    const run::RunConfig& c = cfg[k];
    const Level& L = pl.levels[k];
    const std::string print = fingerprint(emit(c.used));
    LevelSummary s;
    s.out_dir = c.out_dir;
    const fs::path done = c.out_dir / kDone;
    if (fs::exists(done) && !rerun_rest) {
      YAML::Node d = config::load_file(done);
      if (!d["config_fingerprint"] || d["config_fingerprint"].as<std::string>() != print)
        throw InputError(fmt::format(
            "{}: levels[{}]: {} was finished with a different configuration (see {}); delete it "
            "to run the level again",
            pl.file.string(), k, done.string(), (c.out_dir / kLevelYaml).string()));
      s.particles_start = d["particles_start"].as<double>();
      s.particles_end = d["particles_end"].as<double>();
      s.inflow_mass = d["inflow_mass"].as<double>();
      s.outflow_mass = d["outflow_mass"].as<double>();
      s.wall_s = d["wall_s"].as<double>();
      s.status = "done earlier";
      std::fprintf(stderr, "zoom: level %zu of %zu finished earlier (%s): skipped\n", k + 1,
                   cfg.size(), done.c_str());
      out.push_back(s);
      continue;
    }
    rerun_rest = true;  // the levels after this one replay what it records
    fs::create_directories(c.out_dir);
    // One process per level folder, held from the child ICs to the done file.
    const OutputLock lock(c.out_dir);
    std::error_code ec;
    fs::remove(done, ec);
    config::write_yaml(c.used, c.out_dir / kLevelYaml);
    std::optional<fs::path> ckpt;
    if (has_checkpoint(c.out_dir)) ckpt = io::resolve_checkpoint(c.out_dir);
    std::fprintf(stderr, "zoom: level %zu of %zu: %s -> %s%s\n", k + 1, cfg.size(),
                 L.config.c_str(), c.out_dir.c_str(),
                 ckpt ? fmt::format(" (restarting from {})", ckpt->string()).c_str() : "");
    if (!ckpt && k > 0 && L.ics == IcSource::FromParent)
      make_from_parent(cfg[k - 1], c, L, c.ics_file);
    const long long n_threads = threads > 0 ? threads : c.threads;
    if (n_threads > 0) omp_set_num_threads(static_cast<int>(n_threads));
    const auto t0 = std::chrono::steady_clock::now();
    run::run(c, ckpt, true);
    s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.status = ckpt ? "resumed" : "ran";
    if (!read_zoom_csv(c.out_dir / "zoom.csv", s)) {
      s.particles_start = s.particles_end =
          static_cast<double>(io::read_snapshot(c.ics_file).particles.size());
    }
    write_done(c.out_dir, print, s);
    out.push_back(s);
  }
  return out;
}

std::string summary_table(const std::vector<LevelSummary>& s) {
  std::string t =
      fmt::format("{:>5} {:>12} {:>12} {:>12} {:>12} {:>9}  {:<13} {}\n", "level", "n_start",
                  "n_end", "inflow_mass", "outflow_mass", "wall_s", "status", "output");
  for (std::size_t k = 0; k < s.size(); ++k)
    t += fmt::format("{:>5} {:>12.0f} {:>12.0f} {:>12.6g} {:>12.6g} {:>9.2f}  {:<13} {}\n", k + 1,
                     s[k].particles_start, s[k].particles_end, s[k].inflow_mass, s[k].outflow_mass,
                     s[k].wall_s, s[k].status, s[k].out_dir.string());
  return t;
}

}  // namespace multizoom::pipeline
