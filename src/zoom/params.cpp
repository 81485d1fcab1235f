#include "multizoom/zoom/params.hpp"

#include <fmt/format.h>

#include "multizoom/core/error.hpp"
#include "multizoom/zoom/split.hpp"

namespace multizoom::zoom {

config::Section record_schema() {
  using config::key;
  using config::Kind;
  config::Section s{"record", {}};
  s.keys.push_back(
      key("center", Kind::Triple, std::nullopt,
          "centre of the cubic zoom region whose boundary is recorded (top-level frame; "
          "required with size)"));
  s.keys.push_back(key("size", Kind::Double, std::nullopt,
                       "side of the zoom region (recording is on when given; docs/multizoom.md)",
                       0.0, INFINITY, true));
  s.keys.push_back(
      key("grid", Kind::Int, "0",
          "tidal-grid nodes per side (0: region side / (2 mean particle spacings) + 1, or / (1 "
          "spacing) + 1 without near sources)",
          0, 1024));
  s.keys.push_back(key("flush_steps", Kind::Int, "64",
                       "recorded steps per boundary file (also flushed at every checkpoint)", 1,
                       1e9));
  s.keys.push_back(key("flush_mib", Kind::Double, "64",
                       "a boundary file is also written once the pending records hold this many "
                       "MiB (bounds the parent's and the replay's memory)",
                       0.0, 1e6, true));
  s.keys.push_back(key("ghost_margin", Kind::Double, "1.0",
                       "ghosts: gas outside the region within margin times its support H", 0.0,
                       10.0, true));
  s.keys.push_back(key("source_shell", Kind::Double, "2.0",
                       "near sources: particles outside within this many grid spacings of the "
                       "region are recorded as particles, their gravity computed directly by the "
                       "child, not on the grid (0: all on the grid, the paper)",
                       0.0, 64.0));
  return s;
}

config::Section replay_schema() {
  using config::key;
  using config::Kind;
  config::Section s{"replay", {}};
  s.keys.push_back(
      key("dir", Kind::String, std::nullopt,
          "folder of the parent's boundary files (replay is on when given; relative to the "
          "configuration file; docs/multizoom.md)"));
  s.keys.push_back(
      key("refine", Kind::Int, "8",
          "children per parent particle for inflow and ghosts: a cube, 1, 8 (paper), 27, ...", 1,
          1000));
  s.keys.push_back(key("time_interpolation", Kind::String, "linear",
                       "tidal field between records: linear, or none (the latest record, as the "
                       "paper)"));
  s.keys.push_back(key("spatial_interpolation", Kind::String, "cic",
                       "tidal field between grid nodes: cic (trilinear, the paper) or cubic "
                       "(Lagrange through 4 nodes per axis)"));
  s.keys.push_back(key("inflow_dispersion", Kind::Double, "1.0",
                       "velocity dispersion of split inflow clumps, in units of the virial one",
                       0.0, 10.0));
  s.keys.push_back(key("source_softening", Kind::String, "child",
                       "softening of the near sources' gravity: child (no spurious pull across "
                       "the faces, docs/multizoom.md) or parent"));
  s.keys.push_back(key("split_sources", Kind::Bool, "true",
                       "split the near sources by refine (sub-lattice, as the ghosts) before "
                       "computing their gravity"));
  s.keys.push_back(key("outflow_margin", Kind::Double, "0.25",
                       "gas leaving the region is removed once beyond this many of its support H "
                       "outside (0: at the face, the paper)",
                       0.0, 4.0));
  s.keys.push_back(
      key("seed", Kind::Int, "1", "seed of the random rotations and dispersions", 0, 9.0e18));
  return s;
}

RecordParams parse_record(const YAML::Node& s, const std::string& origin) {
  RecordParams r;
  if (!s || !s["size"]) {
    if (s && s["center"])
      throw InputError(
          fmt::format("{}: record.size: required when record.center is given", origin));
    return r;
  }
  r.enabled = true;
  r.size = s["size"].as<double>();
  if (!s["center"])
    throw InputError(fmt::format("{}: record.center: required when record.size is given", origin));
  const YAML::Node c = s["center"];
  if (c.IsScalar()) {
    r.center.fill(c.as<double>());
  } else {
    for (int d = 0; d < 3; ++d) r.center[d] = c[d].as<double>();
  }
  r.grid = s["grid"].as<int>();
  if (r.grid == 1)
    throw InputError(
        fmt::format("{}: record.grid: 1 node cannot be interpolated (0 or >= 2)", origin));
  r.flush_steps = s["flush_steps"].as<std::int64_t>();
  r.flush_mib = s["flush_mib"].as<double>();
  r.ghost_margin = s["ghost_margin"].as<double>();
  r.source_shell = s["source_shell"].as<double>();
  return r;
}

ReplayParams parse_replay(const YAML::Node& s, const std::string& origin,
                          const std::filesystem::path& base_dir) {
  ReplayParams r;
  if (!s || !s["dir"]) return r;
  r.enabled = true;
  r.dir = std::filesystem::path(s["dir"].as<std::string>());
  if (r.dir.is_relative()) r.dir = base_dir / r.dir;
  r.dir = r.dir.lexically_normal();
  r.refine = s["refine"].as<int>();
  if (refine_side(r.refine) == 0)
    throw InputError(
        fmt::format("{}: replay.refine: {} is not a cube (1, 8, 27, ...)", origin, r.refine));
  const std::string ti = s["time_interpolation"].as<std::string>();
  if (ti == "linear")
    r.interpolation = TimeInterpolation::Linear;
  else if (ti == "none")
    r.interpolation = TimeInterpolation::None;
  else
    throw InputError(
        fmt::format("{}: replay.time_interpolation: '{}' is not one of linear, none", origin, ti));
  const std::string si = s["spatial_interpolation"].as<std::string>();
  if (si != "cic" && si != "cubic")
    throw InputError(
        fmt::format("{}: replay.spatial_interpolation: '{}' is not one of cic, cubic", origin, si));
  r.cubic = si == "cubic";
  r.inflow_dispersion = s["inflow_dispersion"].as<double>();
  const std::string ss = s["source_softening"].as<std::string>();
  if (ss != "child" && ss != "parent")
    throw InputError(
        fmt::format("{}: replay.source_softening: '{}' is not one of child, parent", origin, ss));
  r.source_child_softening = ss == "child";
  r.split_sources = s["split_sources"].as<bool>();
  r.outflow_margin = s["outflow_margin"].as<double>();
  r.seed = s["seed"].as<std::uint64_t>();
  return r;
}

}  // namespace multizoom::zoom
