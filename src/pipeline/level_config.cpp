// Reading a pipeline file and generating each level's run configuration.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/pipeline/pipeline.hpp"
#include "multizoom/zoom/split.hpp"

namespace multizoom::pipeline {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kLevelKeys = {
    "config", "region", "refine", "ics", "softening_ratio", "dt_ratio", "replay", "record", "set"};

// Rejects keys of `node` (a mapping) that are not in `valid`, suggesting the closest one.
void check_keys(const YAML::Node& node, const std::vector<std::string>& valid,
                const std::string& where) {
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(valid.begin(), valid.end(), k) != valid.end()) continue;
    const std::string near = config::closest(k, valid);
    throw InputError(fmt::format("{}.{}: unknown key{}", where, k,
                                 near.empty() ? fmt::format(" (valid: {})", fmt::join(valid, ", "))
                                              : fmt::format(" (did you mean '{}'?)", near)));
  }
}

double number(const YAML::Node& n, const std::string& where) {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    throw InputError(fmt::format("{}: expected a finite number", where));
  return v;
}

// A ratio r in (0, 1] (0, 1] for the softening); for the step also 1 / r a whole number.
double ratio(const YAML::Node& n, const std::string& where, bool whole_inverse) {
  const double r = number(n, where);
  if (!(r > 0) || r > 1) throw InputError(fmt::format("{}: {} must lie in (0, 1]", where, r));
  if (whole_inverse && std::abs(1 / r - std::round(1 / r)) > 1e-9 / r)
    throw InputError(fmt::format(
        "{}: {} must be 1 / n for a whole n (the child's steps must fall on the parent's records)",
        where, r));
  return r;
}

fs::path resolve(const fs::path& base, const std::string& p) {
  fs::path f(p);
  return (f.is_absolute() ? f : base / f).lexically_normal();
}

// Sets node[a][b], making node[a] a mapping when missing.
void set2(YAML::Node node, const std::string& a, const std::string& b, const YAML::Node& v) {
  if (!node[a] || !node[a].IsMap()) node[a] = YAML::Node(YAML::NodeType::Map);
  node[a][b] = v;
}

bool has2(const YAML::Node& node, const std::string& a, const std::string& b) {
  return node[a] && node[a].IsMap() && node[a][b];
}

YAML::Node triple(const std::array<double, 3>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

Level parse_level(const YAML::Node& e, std::size_t k, const fs::path& base,
                  const std::string& where) {
  if (!e.IsMap())
    throw InputError(fmt::format("{}: expected a mapping with a 'config' key", where));
  check_keys(e, kLevelKeys, where);
  Level L;
  if (!e["config"] || !e["config"].IsScalar())
    throw InputError(fmt::format("{}.config: required key is missing", where));
  L.config = resolve(base, e["config"].as<std::string>());
  if (!fs::is_regular_file(L.config))
    throw InputError(fmt::format("{}.config: {}: no such file", where, L.config.string()));
  if (k == 0) {
    for (const char* key : {"region", "refine", "ics", "softening_ratio", "dt_ratio", "replay"})
      if (e[key])
        throw InputError(fmt::format(
            "{}.{}: only levels after the first have this key (level 1 is an ordinary run)", where,
            key));
  } else {
    const YAML::Node r = e["region"];
    if (!r) throw InputError(fmt::format("{}.region: required key is missing", where));
    if (!r.IsMap()) throw InputError(fmt::format("{}.region: expected {{center, size}}", where));
    check_keys(r, {"center", "size"}, where + ".region");
    if (!r["center"])
      throw InputError(fmt::format("{}.region.center: required key is missing", where));
    if (!r["size"]) throw InputError(fmt::format("{}.region.size: required key is missing", where));
    const YAML::Node c = r["center"];
    if (c.IsScalar()) {
      L.center.fill(number(c, where + ".region.center"));
    } else if (c.IsSequence() && c.size() == 3) {
      for (int d = 0; d < 3; ++d)
        L.center[d] = number(c[d], fmt::format("{}.region.center[{}]", where, d));
    } else {
      throw InputError(fmt::format("{}.region.center: expected a number or a list of 3", where));
    }
    L.size = number(r["size"], where + ".region.size");
    if (!(L.size > 0))
      throw InputError(fmt::format("{}.region.size: {} must be positive", where, L.size));
    if (e["refine"]) {
      const double v = number(e["refine"], where + ".refine");
      L.refine = static_cast<int>(v);
      if (v != L.refine || zoom::refine_side(L.refine) == 0)
        throw InputError(
            fmt::format("{}.refine: {} is not a cube of a whole number (1, 8, 27, ...)", where, v));
    }
    L.ics = IcSource::FromParent;
    if (e["ics"]) {
      if (!e["ics"].IsScalar())
        throw InputError(fmt::format(
            "{}.ics: expected from_parent or the path of an HDF5 file, got a {} (line {})", where,
            e["ics"].IsMap() ? "mapping" : "list", e["ics"].Mark().line + 1));
      const std::string s = e["ics"].as<std::string>();
      if (s != "from_parent") {
        L.ics = IcSource::File;
        L.ics_file = resolve(base, s);
        if (!fs::is_regular_file(L.ics_file))
          throw InputError(
              fmt::format("{}.ics: {}: no such file (give from_parent or an HDF5 file)", where,
                          L.ics_file.string()));
      }
    }
    if (e["softening_ratio"])
      L.softening_ratio = ratio(e["softening_ratio"], where + ".softening_ratio", false);
    if (e["dt_ratio"]) L.dt_ratio = ratio(e["dt_ratio"], where + ".dt_ratio", true);
    if (e["replay"]) {
      if (!e["replay"].IsMap())
        throw InputError(fmt::format("{}.replay: expected a mapping", where));
      for (const char* key : {"dir", "refine"})
        if (e["replay"][key])
          throw InputError(
              fmt::format("{}.replay.{}: set by the pipeline (from the parent's output "
                          "and the level's refine)",
                          where, key));
      L.replay = e["replay"];
    }
  }
  if (e["record"]) {
    if (!e["record"].IsMap()) throw InputError(fmt::format("{}.record: expected a mapping", where));
    for (const char* key : {"center", "size"})
      if (e["record"][key])
        throw InputError(
            fmt::format("{}.record.{}: set by the pipeline (the next level's region)", where, key));
    L.record = e["record"];
  }
  if (e["set"]) {
    const YAML::Node s = e["set"];
    if (s.IsScalar()) {
      L.sets.push_back(s.as<std::string>());
    } else if (s.IsSequence()) {
      for (const auto& x : s) {
        if (!x.IsScalar())
          throw InputError(fmt::format("{}.set: expected section.key=value strings", where));
        L.sets.push_back(x.as<std::string>());
      }
    } else {
      throw InputError(fmt::format("{}.set: expected a list of section.key=value strings", where));
    }
  }
  return L;
}

}  // namespace

Pipeline load_pipeline(const fs::path& file) {
  const YAML::Node root = config::load_file(file);
  const std::string name = file.string();
  if (!root.IsMap() || !root["levels"])
    throw InputError(fmt::format("{}: levels: required key is missing", name));
  check_keys(root, {"levels"}, name + ":");
  const YAML::Node lv = root["levels"];
  if (!lv.IsSequence() || lv.size() == 0)
    throw InputError(fmt::format("{}: levels: expected a non-empty list of levels", name));
  Pipeline pl;
  pl.file = fs::absolute(file);
  const fs::path base = pl.file.parent_path();
  for (std::size_t k = 0; k < lv.size(); ++k)
    pl.levels.push_back(parse_level(lv[k], k, base, fmt::format("{}: levels[{}]", name, k)));
  // Each region inside the previous one (the region of level 2 is checked against the box by
  // the run).
  for (std::size_t k = 2; k < pl.levels.size(); ++k) {
    const Level &a = pl.levels[k - 1], &b = pl.levels[k];
    for (int d = 0; d < 3; ++d) {
      const double tol = 1e-12 * a.size;
      if (b.center[d] - 0.5 * b.size < a.center[d] - 0.5 * a.size - tol ||
          b.center[d] + 0.5 * b.size > a.center[d] + 0.5 * a.size + tol)
        throw InputError(fmt::format(
            "{}: levels[{}].region: must lie inside levels[{}].region along {} ([{}, {}] is not "
            "inside [{}, {}])",
            name, k, k - 1, "xyz"[d], b.center[d] - 0.5 * b.size, b.center[d] + 0.5 * b.size,
            a.center[d] - 0.5 * a.size, a.center[d] + 0.5 * a.size));
    }
  }
  return pl;
}

run::RunConfig level_config(const Pipeline& pl, std::size_t k, const run::RunConfig* parent) {
  const Level& L = pl.levels[k];
  const fs::path base = L.config.parent_path();
  const std::string origin =
      fmt::format("{} (levels[{}] of {})", L.config.string(), k, pl.file.string());
  YAML::Node tree = config::load_file(L.config);
  if (!tree.IsMap()) tree = YAML::Node(YAML::NodeType::Map);
  for (const std::string& s : L.sets) {
    auto [path, value] = config::parse_override(s);
    if (path.size() == 1)
      tree[path[0]] = value;
    else
      set2(tree, path[0], path[1], value);
  }
  // Paths made absolute, so that the generated file works from the output folder.
  auto path_value = [&](const char* sec, const char* key) {
    const YAML::Node v = tree[sec][key];
    if (!v.IsScalar() || v.Scalar().empty())
      throw InputError(fmt::format("{}: {}.{}: expected a path (a string), got a {} (line {})",
                                   L.config.string(), sec, key,
                                   v.IsMap()        ? "mapping"
                                   : v.IsSequence() ? "list"
                                                    : "null",
                                   v.Mark().line + 1));
    return v.Scalar();
  };
  const fs::path out_dir =
      resolve(base, has2(tree, "output", "dir") ? path_value("output", "dir") : "out");
  set2(tree, "output", "dir", YAML::Node(out_dir.string()));
  for (const auto& [sec, key] : {std::pair{"ics", "file"}, {"ghosts", "file"}, {"replay", "dir"}})
    if (has2(tree, sec, key))
      set2(tree, sec, key, YAML::Node(resolve(base, path_value(sec, key)).string()));

  if (k + 1 < pl.levels.size()) {
    const Level& next = pl.levels[k + 1];
    if (next.record)
      for (const auto& kv : next.record)
        set2(tree, "record", kv.first.as<std::string>(), kv.second);
    set2(tree, "record", "center", triple(next.center));
    set2(tree, "record", "size", YAML::Node(next.size));
  }
  if (k > 0 && parent) {
    const run::RunConfig& P = *parent;
    if (L.replay)
      for (const auto& kv : L.replay) set2(tree, "replay", kv.first.as<std::string>(), kv.second);
    set2(tree, "replay", "dir", YAML::Node((P.out_dir / "boundary").string()));
    set2(tree, "replay", "refine", YAML::Node(L.refine));
    if (L.ics == IcSource::FromParent)
      set2(tree, "ics", "file", YAML::Node((out_dir / "ics_from_parent.hdf5").string()));
    else if (L.ics == IcSource::File)
      set2(tree, "ics", "file", YAML::Node(L.ics_file.string()));
    // The top-level frame, units and times of the parent unless the level gives them.
    if (!has2(tree, "box", "size") && P.box) set2(tree, "box", "size", triple(*P.box));
    if (!has2(tree, "box", "periodic")) set2(tree, "box", "periodic", YAML::Node(P.periodic));
    if (!tree["units"] && P.used["units"]) tree["units"] = YAML::Clone(P.used["units"]);
    if (!tree["cosmology"] && P.used["cosmology"])
      tree["cosmology"] = YAML::Clone(P.used["cosmology"]);
    if (!P.cosmology.enabled) {
      if (!has2(tree, "time", "begin")) set2(tree, "time", "begin", YAML::Node(P.t_begin));
      if (!has2(tree, "time", "end")) set2(tree, "time", "end", YAML::Node(P.t_end));
    }
    const std::string where = fmt::format("{}: levels[{}]", pl.file.string(), k);
    if (has2(tree, "time", "dt")) {
      if (L.dt_ratio)
        throw InputError(fmt::format("{}.dt_ratio: {} also gives time.dt; keep one of them", where,
                                     L.config.string()));
    } else {
      set2(tree, "time", "dt", YAML::Node(P.dt * L.dt_ratio.value_or(kDefaultRatio)));
    }
    if (has2(tree, "gravity", "softening")) {
      if (L.softening_ratio)
        throw InputError(
            fmt::format("{}.softening_ratio: {} also gives gravity.softening; keep "
                        "one of them",
                        where, L.config.string()));
    } else if (P.gravity.softening > 0) {
      set2(tree, "gravity", "softening",
           YAML::Node(P.gravity.softening * L.softening_ratio.value_or(kDefaultRatio)));
    }
  }
  return run::parse_run_config(tree, origin, base, {});
}

}  // namespace multizoom::pipeline
