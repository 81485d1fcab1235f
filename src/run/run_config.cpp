#include "multizoom/run/run_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "multizoom/core/error.hpp"
#include "multizoom/cosmology/background.hpp"
#include "multizoom/run/registry.hpp"
#include "multizoom/zoom/params.hpp"

namespace multizoom::run {

namespace {

using config::Key;
using config::Kind;

using config::key;
using config::required_key;

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  std::filesystem::path path(p);
  return (path.is_absolute() ? path : base / path).lexically_normal();
}

}  // namespace

void check_time_grid(double t_begin, double t_end, double dt, const std::string& origin) {
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || !std::isfinite(dt) || !(dt > 0))
    throw InputError(fmt::format("{}: time: begin {}, end {} and dt {} must be finite, dt > 0",
                                 origin, t_begin, t_end, dt));
  // A step must move the time by many units in the last place: below that, t + dt rounds to t
  // (or nearly) and the run would never end.
  const double scale = std::max(std::abs(t_begin), std::abs(t_end));
  if (!(dt >= kMinStepFraction * scale))
    throw InputError(fmt::format(
        "{}: time.dt = {} is too small for times up to {}: t + dt would round to t (or within "
        "{:g} of it) in double precision; shift time.begin towards 0 or take a longer step",
        origin, dt, scale, kMinStepFraction));
  const double steps = (t_end - t_begin) / dt;
  if (!(steps <= kMaxSteps))
    throw InputError(
        fmt::format("{}: time.dt = {}: (time.end - time.begin) / dt = {:.3g} steps, "
                    "more than the {:.3g} a run may take",
                    origin, dt, steps, kMaxSteps));
}

config::Schema run_schema() {
  config::Schema s;
  s.add({"ics",
         {required_key("file", Kind::String,
                       "initial conditions, HDF5 in the GADGET-4 layout "
                       "(relative to the configuration file; docs/io.md)")}});
  s.add(
      {"box",
       {key("size", Kind::Triple, std::nullopt,
            "box side, or [Lx, Ly, Lz]; defaults to the IC's /Header/BoxSize", 0.0, INFINITY, true),
        key("periodic", Kind::Bool, "false",
            "periodic boundaries (positions wrapped into [0, L) after each drift)")}});
  s.add({"units",
         {key("G", Kind::Double, std::nullopt,
              "Newton's constant in internal units (idealised runs); default 1 without a unit "
              "system; with the cgs keys, within 1 % of the derived G (docs/units.md)",
              0.0, INFINITY, true),
          key("length_in_cm", Kind::Double, std::nullopt, "internal length unit in cm", 0.0,
              INFINITY, true),
          key("mass_in_g", Kind::Double, std::nullopt, "internal mass unit in g", 0.0, INFINITY,
              true),
          key("velocity_in_cm_per_s", Kind::Double, std::nullopt, "internal velocity unit in cm/s",
              0.0, INFINITY, true)}});
  s.add(
      {"time",
       {key("begin", Kind::Double, "0.0", "start time"),
        key("end", Kind::Double, std::nullopt,
            "end time, > time.begin (required unless cosmology.enabled: then from "
            "cosmology.z_end)"),
        required_key("dt", Kind::Double,
                     "fixed time step; with courant > 0 the largest step (docs/integration.md)",
                     0.0, INFINITY, true),
        key("courant", Kind::Double, "0.0",
            "Courant factor C of a global adaptive step min(dt, C min_i H_i / v_sig,i) for SPH "
            "runs (0: fixed step dt; GADGET-2 uses ~0.15 with this H; "
            "docs/integration.md#adaptive-steps-timecourant)",
            0.0, 1.0),
        key("dt_min", Kind::Double, "0.0",
            "the run stops with an error (exit status 1) when the adaptive step falls below this; "
            "must be < time.dt",
            0.0)}});
  s.add({"ghosts",
         {key("file", Kind::String, std::nullopt,
              "SPH ghost particles (HDF5, PartType0 with Coordinates, Velocities, Masses, "
              "InternalEnergy, Density, SmoothingLength): neighbours in the SPH sums, not evolved, "
              "moving at their own constant velocity (docs/sph.md#ghost-particles)")}});
  s.add(
      {"output",
       {key("dir", Kind::String, "\"out\"", "output folder (relative to the configuration file)"),
        key("redshifts", Kind::DoubleList, std::nullopt,
            "snapshot redshifts, z_end to z_begin (comoving runs, instead of times)"),
        key("times", Kind::DoubleList, std::nullopt,
            "snapshot times, >= time.begin, each once (sorted); default: one snapshot at time.end; "
            "snapshot_0000.hdf5 is the first"),
        key("timeline_every", Kind::Int, "1",
            "steps between timeline.csv rows (rows at snapshot times and at the end are always "
            "written)",
            1.0)}});
  s.add(gravity::schema());
  s.add(sph::schema());
  s.add(cosmology::schema());
  // The registered modules' sections (src/run/modules.def: the zoom's record and replay, ...).
  for (const auto& sec : module_schema().sections) s.add(sec);
  s.add({"checkpoint",
         {key("every_steps", Kind::Int, "1000", "steps between checkpoints (0: only at the end)",
              0.0),
          key("every_seconds", Kind::Double, "0.0",
              "wall-clock seconds between checkpoints (0: off)", 0.0),
          key("keep", Kind::Int, "2", "number of newest checkpoints kept in OUTDIR/checkpoints/",
              1.0)}});
  s.add({"diagnostics",
         {key("energy_warning", Kind::Double, "0.01",
              "warn once when |E - E0| / |E0| exceeds this in a run without energy sources "
              "(no comoving integration, replay or ghosts); 0: off "
              "(docs/integration.md#checks-during-a-run)",
              0.0)}});
  s.add({"",
         {key("threads", Kind::Int, "0",
              "OpenMP threads (0: OMP_NUM_THREADS or all cores; --threads overrides it)", 0.0,
              4096.0)}});
  return s;
}

Units parse_units(const YAML::Node& u, const std::string& origin) {
  const int n_cgs =
      (u["length_in_cm"] ? 1 : 0) + (u["mass_in_g"] ? 1 : 0) + (u["velocity_in_cm_per_s"] ? 1 : 0);
  if (n_cgs != 0 && n_cgs != 3)
    throw InputError(
        fmt::format("{}: units: give all three of length_in_cm, mass_in_g and "
                    "velocity_in_cm_per_s, or only G",
                    origin));
  if (n_cgs == 0) return Units::idealised(u["G"] ? u["G"].as<double>() : 1.0);
  Units units = Units::from_cgs(u["length_in_cm"].as<double>(), u["mass_in_g"].as<double>(),
                                u["velocity_in_cm_per_s"].as<double>());
  if (u["G"]) {
    // An explicit G overrides the derived one (e.g. GADGET's older 6.672e-8), but only as a
    // refinement: a value more than 1% away is a mistake in one of the keys.
    const double g = u["G"].as<double>();
    if (std::abs(g / units.G - 1.0) > 1e-2)
      throw InputError(
          fmt::format("{}: units.G = {} contradicts the unit system (G = {:.8g} "
                      "there, CODATA 2018); give either G or the unit system",
                      origin, g, units.G));
    units.G = g;
  }
  return units;
}

config::Schema accel_schema() {
  config::Schema s = run_schema();
  for (auto& sec : s.sections)
    for (auto& k : sec.keys)
      if (!k.dflt) k.optional = true;
  return s;
}

namespace {

// The time section (and the cosmology it depends on): begin, end, step, Courant factor, ghosts.
std::optional<cosmology::Background> parse_times(RunConfig& c, YAML::Node& used,
                                                 const std::string& origin,
                                                 const std::filesystem::path& base_dir) {
  c.cosmology = cosmology::parse(used["cosmology"], c.units, origin);
  std::optional<cosmology::Background> bg;
  if (c.cosmology.enabled) {
    // Cosmic time from the big bang; the run's begin and end from the redshifts.
    bg.emplace(c.cosmology.densities);
    for (const char* k : {"begin", "end"})
      if (used["time"][k] && !(std::string(k) == "begin" && used["time"][k].as<double>() == 0.0))
        throw InputError(
            fmt::format("{}: time.{}: not used with cosmology.enabled (the run "
                        "goes from cosmology.z_begin to z_end)",
                        origin, k));
    c.t_begin = bg->time(c.cosmology.a_begin());
    c.t_end = bg->time(c.cosmology.a_end());
    if (used["time"]["courant"].as<double>() > 0)
      throw InputError(
          fmt::format("{}: time.courant: adaptive steps are not available in "
                      "comoving runs yet (fixed steps of cosmic time)",
                      origin));
  } else {
    if (!used["time"]["end"])
      throw InputError(fmt::format("{}: time.end: required key is missing", origin));
    if (used["output"]["redshifts"])
      throw InputError(
          fmt::format("{}: output.redshifts: only with cosmology.enabled (use "
                      "output.times)",
                      origin));
    c.t_begin = used["time"]["begin"].as<double>();
    c.t_end = used["time"]["end"].as<double>();
  }
  c.dt = used["time"]["dt"].as<double>();
  c.courant = used["time"]["courant"].as<double>();
  c.dt_min = used["time"]["dt_min"].as<double>();
  if (c.dt_min >= c.dt)
    throw InputError(fmt::format("{}: time.dt_min ({}) must be smaller than time.dt ({})", origin,
                                 c.dt_min, c.dt));
  if (used["ghosts"] && used["ghosts"]["file"]) {
    c.ghosts_file = resolve(base_dir, used["ghosts"]["file"].as<std::string>());
    used["ghosts"]["file"] = c.ghosts_file.string();
  }
  if (!(c.t_end > c.t_begin))
    throw InputError(fmt::format("{}: time.end ({}) must be greater than time.begin ({})", origin,
                                 c.t_end, c.t_begin));
  check_time_grid(c.t_begin, c.t_end, c.dt, origin);

  return bg;
}

// The output section: the folder and the sorted snapshot times (from redshifts when comoving).
void parse_outputs(RunConfig& c, YAML::Node& used, const std::string& origin,
                   const std::filesystem::path& base_dir,
                   const std::optional<cosmology::Background>& bg) {
  c.out_dir = resolve(base_dir, used["output"]["dir"].as<std::string>());
  used["output"]["dir"] = c.out_dir.string();
  if (used["output"]["redshifts"]) {
    if (used["output"]["times"])
      throw InputError(fmt::format("{}: output.redshifts: give either times or redshifts", origin));
    const YAML::Node zs = used["output"]["redshifts"];
    std::vector<double> z;
    if (zs.IsSequence())
      for (const auto& v : zs) z.push_back(v.as<double>());
    else
      z.push_back(zs.as<double>());
    for (double v : z) {
      if (v > c.cosmology.z_begin || v < c.cosmology.z_end)
        throw InputError(
            fmt::format("{}: output.redshifts: {} is outside z_begin = {} .. z_end "
                        "= {}",
                        origin, v, c.cosmology.z_begin, c.cosmology.z_end));
      c.out_times.push_back(v == c.cosmology.z_end ? c.t_end : bg->time(1.0 / (1.0 + v)));
    }
    std::sort(c.out_times.begin(), c.out_times.end());
    if (std::adjacent_find(c.out_times.begin(), c.out_times.end()) != c.out_times.end())
      throw InputError(fmt::format("{}: output.redshifts: a redshift appears twice", origin));
  } else if (used["output"]["times"]) {
    const YAML::Node t = used["output"]["times"];
    if (t.IsSequence())
      for (const auto& v : t) c.out_times.push_back(v.as<double>());
    else
      c.out_times.push_back(t.as<double>());
    for (double v : c.out_times)
      if (v < c.t_begin)
        throw InputError(
            fmt::format("{}: output.times: {} is before time.begin ({})", origin, v, c.t_begin));
    std::sort(c.out_times.begin(), c.out_times.end());
    if (std::adjacent_find(c.out_times.begin(), c.out_times.end()) != c.out_times.end())
      throw InputError(fmt::format("{}: output.times: a time appears twice", origin));
  } else {
    c.out_times = {c.t_end};
  }
}

}  // namespace

RunConfig parse_run_config(const YAML::Node& root, const std::string& origin,
                           const std::filesystem::path& base_dir,
                           const std::vector<std::string>& overrides) {
  RunConfig c;
  c.origin = origin;
  YAML::Node used = config::validate(run_schema(), root, origin, overrides);
  // Modules' sections the configuration does not give are not recorded (registry.hpp).
  for (const std::string& name : quiet_sections()) {
    bool given = root.IsMap() && root[name];
    for (const std::string& o : overrides) given = given || o.starts_with(name + ".");
    if (!given) used.remove(name);
  }

  c.ics_file = resolve(base_dir, used["ics"]["file"].as<std::string>());
  used["ics"]["file"] = c.ics_file.string();

  const YAML::Node box = used["box"];
  if (box["size"]) {
    if (box["size"].IsSequence())
      c.box = {box["size"][0].as<double>(), box["size"][1].as<double>(),
               box["size"][2].as<double>()};
    else
      c.box = {box["size"].as<double>(), box["size"].as<double>(), box["size"].as<double>()};
  }
  c.periodic = box["periodic"].as<bool>();

  c.units = parse_units(used["units"], origin);
  if (!used["units"]["G"]) used["units"]["G"] = c.units.G;

  const std::optional<cosmology::Background> bg = parse_times(c, used, origin, base_dir);
  parse_outputs(c, used, origin, base_dir, bg);
  c.timeline_every = used["output"]["timeline_every"].as<std::int64_t>();

  c.gravity = gravity::parse(used["gravity"], c.units.G, origin);
  c.hydro = sph::parse(used["hydro"], origin);
  c.checkpoint_every = used["checkpoint"]["every_steps"].as<std::int64_t>();
  c.checkpoint_seconds = used["checkpoint"]["every_seconds"].as<double>();
  c.checkpoint_keep = used["checkpoint"]["keep"].as<std::int64_t>();
  c.threads = used["threads"].as<std::int64_t>();
  c.energy_warning = used["diagnostics"]["energy_warning"].as<double>();
  c.record = zoom::parse_record(used["record"], origin);
  c.replay = zoom::parse_replay(used["replay"], origin, base_dir);
  if (c.replay.enabled) {
    used["replay"]["dir"] = c.replay.dir.string();
    if (c.courant > 0)
      throw InputError(
          fmt::format("{}: time.courant: adaptive steps are not available with "
                      "replay (the steps must meet the parent's record times)",
                      origin));
  }

  if (c.periodic && c.gravity.enabled) {
    if (c.box && !((*c.box)[0] == (*c.box)[1] && (*c.box)[1] == (*c.box)[2]))
      throw InputError(fmt::format("{}: box.size: periodic gravity needs a cube, got [{}, {}, {}]",
                                   origin, (*c.box)[0], (*c.box)[1], (*c.box)[2]));
    if (c.box) c.gravity.box = (*c.box)[0];  // else set from the IC header when the run starts
  }
  c.used = used;
  return c;
}

RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides) {
  const YAML::Node root = config::load_file(file);
  const auto base = std::filesystem::absolute(file).parent_path();
  return parse_run_config(root, file.string(), base, overrides);
}

}  // namespace multizoom::run
