#include "multizoom/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include "h5.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/core/version.hpp"

namespace multizoom::io {

namespace {

void write_particles(hid_t file, const char* group, const Particles& p) {
  h5::Handle g = h5::create_group(file, group);
  const hsize_t n = p.size();
  for_each_field(p, [&](const auto& v, const Field& f) {
    if (!(f.use & kInCheckpoint)) return;
    using T = std::decay_t<decltype(v[0])>;
    if constexpr (std::is_same_v<T, double>)
      h5::write_doubles(g.get(), f.name, v.data(), n, 1);
    else if constexpr (std::is_same_v<T, std::uint64_t>)
      h5::write_u64(g.get(), f.name, v.data(), n);
    else
      h5::write_u8(g.get(), f.name, v.data(), n);
  });
}

// Every checkpoint field of the table; a field not marked kRequired that the file lacks (written
// by a version before it existed) reads as zero.
Particles read_particles(hid_t file, const char* group, const std::string& name) {
  h5::Handle g = h5::open_group(file, group);
  const std::string pw = fmt::format("{}: /{}", name, group);
  if (!h5::exists(g.get(), "id")) throw InputError(fmt::format("{}/id: dataset missing", pw));
  const std::size_t n = h5::read_u64(g.get(), "id", pw).size();
  Particles p;
  p.resize(n);
  for_each_field(p, [&](auto& v, const Field& f) {
    if (!(f.use & kInCheckpoint)) return;
    if (!(f.use & kRequired) && !h5::exists(g.get(), f.name)) return;
    using T = std::decay_t<decltype(v[0])>;
    if constexpr (std::is_same_v<T, double>)
      v = h5::read_doubles(g.get(), f.name, pw);
    else if constexpr (std::is_same_v<T, std::uint64_t>)
      v = h5::read_u64(g.get(), f.name, pw);
    else
      v = h5::read_u8(g.get(), f.name, pw);
  });
  // Lengths once every dataset is known to be there (a missing one is named first).
  for_each_field(p, [&](const auto& v, const Field& f) {
    if (v.size() != n)
      throw InputError(fmt::format("{}/{}: length differs from /{}/id", pw, f.name, group));
  });
  return p;
}

// Checks a checkpoint's particles as strictly as ICs: at least one (for the particles), finite
// state, every field within its range (the table's: positive masses, known types and phases,
// non-negative gas fields), unique IDs.
void validate_particles(const Particles& p, const std::string& where, bool need_particles) {
  if (need_particles && p.size() == 0)
    throw InputError(fmt::format("{}: holds no particles", where));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(p.mass[i] > 0))
      throw InputError(fmt::format("{}/mass: mass {} of particle ID {} is not positive", where,
                                   p.mass[i], p.id[i]));
  for_each_field(p, [&](const auto& v, const Field& f) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double x = static_cast<double>(v[i]);
      if (!std::isfinite(x))
        throw InputError(
            fmt::format("{}/{}: non-finite value {} of particle ID {}", where, f.name, x, p.id[i]));
      if (x < f.lo || x > f.hi)
        throw InputError(fmt::format("{}/{}: value {} of particle ID {} is outside [{}, {}]", where,
                                     f.name, x, p.id[i], f.lo, f.hi));
    }
  });
  std::vector<std::uint64_t> sorted = p.id;
  std::sort(sorted.begin(), sorted.end());
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw InputError(fmt::format("{}/id: ID {} appears more than once", where, *dup));
}

// /Modules/<name>: one attribute per entry, and Entries ("key:u64,key:f64,key:str") naming them
// with their types, so that integers come back as integers.
void write_modules(hid_t file, const std::vector<ModuleState>& modules) {
  if (modules.empty()) return;
  h5::Handle root = h5::create_group(file, "Modules");
  for (const ModuleState& m : modules) {
    h5::Handle g = h5::create_group(root.get(), m.module);
    std::string entries;
    for (const auto& [k, v] : m.entries) {
      if (k.find_first_of(",:") != std::string::npos || k == "Entries")
        throw RunError(fmt::format(
            "module {}: state key '{}' contains ',' or ':' or is the reserved 'Entries'", m.module,
            k));
      entries += (entries.empty() ? "" : ",") + k;
      if (const auto* u = std::get_if<std::uint64_t>(&v)) {
        entries += ":u64";
        h5::write_attr_u64(g.get(), k, {*u});
      } else if (const auto* d = std::get_if<double>(&v)) {
        entries += ":f64";
        h5::write_attr(g.get(), k, *d);
      } else {
        entries += ":str";
        h5::write_attr(g.get(), k, std::get<std::string>(v));
      }
    }
    h5::write_attr(g.get(), "Entries", entries);
  }
}

std::vector<ModuleState> read_modules(hid_t file, const std::string& name) {
  std::vector<ModuleState> out;
  h5::Handle root = h5::open_group(file, "Modules");
  std::vector<std::string> groups;
  const herr_t listed = H5Literate(
      root.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* n, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(n);
        return 0;
      },
      &groups);
  if (listed < 0)
    throw InputError(fmt::format("{}: /Modules: cannot list the modules' groups", name));
  for (const std::string& gname : groups) {
    const std::string what = fmt::format("{}: /Modules/{}", name, gname);
    if (H5Oexists_by_name(root.get(), gname.c_str(), H5P_DEFAULT) <= 0)
      throw InputError(fmt::format("{}: not a group", what));
    H5O_info_t info;
    if (H5Oget_info_by_name2(root.get(), gname.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 ||
        info.type != H5O_TYPE_GROUP)
      throw InputError(fmt::format("{}: not a group", what));
    h5::Handle g = h5::open_group(root.get(), gname);
    ModuleState m;
    m.module = gname;
    const std::string entries = h5::read_attr_string(g.get(), "Entries", what);
    std::size_t start = 0;
    while (start < entries.size()) {
      const std::size_t end = std::min(entries.find(',', start), entries.size());
      const std::string item = entries.substr(start, end - start);
      start = end + 1;
      const std::size_t colon = item.rfind(':');
      if (colon == std::string::npos)
        throw InputError(fmt::format("{}/Entries: '{}' has no type", what, item));
      const std::string key = item.substr(0, colon), type = item.substr(colon + 1);
      if (type == "u64") {
        const auto v = h5::read_attr_u64(g.get(), key, what);
        if (v.size() != 1) throw InputError(fmt::format("{}/{}: expected one value", what, key));
        m.set(key, v[0]);
      } else if (type == "f64") {
        m.set(key, h5::read_attr_double(g.get(), key, what));
      } else if (type == "str") {
        m.set(key, h5::read_attr_string(g.get(), key, what));
      } else {
        throw InputError(fmt::format("{}/Entries: unknown type '{}' of '{}'", what, type, key));
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

// Checkpoints written before the module seam: the zoom's counters zoom_* become module "zoom"'s
// entries, zoom_next_id the run's next ID.
std::vector<ModuleState> legacy_modules(RunState& s) {
  ModuleState zoom;
  zoom.module = "zoom";
  std::vector<std::pair<std::string, double>> kept;
  for (const auto& [k, v] : s.counters) {
    if (k == "zoom_next_id")
      s.next_id = static_cast<std::uint64_t>(v);
    else if (k.starts_with("zoom_"))
      zoom.set(k.substr(5), v);
    else
      kept.emplace_back(k, v);
  }
  s.counters = kept;
  if (zoom.entries.empty()) return {};
  return {zoom};
}

}  // namespace

std::string checkpoint_name(std::uint64_t step) {
  return fmt::format("checkpoint_{:010d}.hdf5", step);
}

void write_checkpoint(const std::filesystem::path& file, const Particles& p, const RunState& s,
                      const Particles& ghosts) {
  const std::string final_path = file.string();
  const std::string tmp = final_path + ".tmp";
  try {
    h5::Handle f = h5::create(tmp);
    h5::Handle st = h5::create_group(f.get(), "State");
    h5::write_attr(st.get(), "Step", static_cast<std::int64_t>(s.step));
    h5::write_attr(st.get(), "Time", s.time);
    h5::write_attr(st.get(), "NextOutput", static_cast<std::int64_t>(s.next_output));
    h5::write_attr(st.get(), "WallSeconds", s.wall_s);
    h5::write_attr(st.get(), "Threads", s.threads);
    h5::write_attr(st.get(), "StepLimit", s.step_limit);
    h5::write_attr(st.get(), "Configuration", s.config_yaml);
    h5::write_attr(st.get(), "CodeVersion", code_version());
    if (!s.counters.empty()) {
      std::string names;
      std::vector<double> values;
      for (const auto& [k, v] : s.counters) {
        names += (names.empty() ? "" : ",") + k;
        values.push_back(v);
      }
      h5::write_attr(st.get(), "CounterNames", names);
      h5::write_attr(st.get(), "CounterValues", values);
    }
    h5::write_attr_u64(st.get(), "NextID", {s.next_id});
    write_modules(f.get(), s.modules);
    write_particles(f.get(), "Particles", p);
    if (ghosts.size() > 0) write_particles(f.get(), "Ghosts", ghosts);
    h5::commit(f, tmp, final_path);
  } catch (const RunError& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw h5::in_file(e, tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

Particles read_checkpoint(const std::filesystem::path& file, RunState& s, Particles* ghosts) {
  const std::string name = file.string();
  h5::Handle f = h5::open_read(name);
  if (!h5::exists(f.get(), "State") || !h5::exists(f.get(), "Particles"))
    throw InputError(
        fmt::format("{}: not a multizoom checkpoint (groups /State and /Particles "
                    "expected)",
                    name));
  h5::Handle st = h5::open_group(f.get(), "State");
  const std::string what = name + ": /State";
  // Counts stored as doubles or integers: refused unless exact non-negative integers.
  auto count = [&](const char* attr) {
    const auto v = h5::read_attr_u64(st.get(), attr, what);
    if (v.size() != 1)
      throw InputError(
          fmt::format("{}: attribute '{}' has {} values, expected one", what, attr, v.size()));
    return v[0];
  };
  s.step = count("Step");
  s.time = h5::read_attr_double(st.get(), "Time", what);
  if (!std::isfinite(s.time))
    throw InputError(fmt::format("{}/Time: {} is not a finite time", what, s.time));
  s.next_output = count("NextOutput");
  s.wall_s = h5::read_attr_double(st.get(), "WallSeconds", what);
  s.threads = static_cast<std::int64_t>(count("Threads"));
  // Absent in checkpoints of versions before adaptive steps: no limit.
  s.step_limit = H5Aexists(st.get(), "StepLimit") > 0
                     ? h5::read_attr_double(st.get(), "StepLimit", what)
                     : INFINITY;
  if (!(s.step_limit > 0))
    throw InputError(fmt::format("{}/StepLimit: {} must be positive", what, s.step_limit));
  s.config_yaml = h5::read_attr_string(st.get(), "Configuration", what);
  s.counters.clear();
  if (H5Aexists(st.get(), "CounterNames") > 0) {
    const std::string names = h5::read_attr_string(st.get(), "CounterNames", what);
    const auto values = h5::read_attr_doubles(st.get(), "CounterValues", what);
    std::size_t start = 0;
    for (double v : values) {
      const std::size_t end = std::min(names.find(',', start), names.size());
      s.counters.emplace_back(names.substr(start, end - start), v);
      start = end + 1;
    }
  }
  s.next_id = H5Aexists(st.get(), "NextID") > 0 ? count("NextID") : 0;
  s.modules = h5::exists(f.get(), "Modules") ? read_modules(f.get(), name) : legacy_modules(s);
  Particles p = read_particles(f.get(), "Particles", name);
  validate_particles(p, name + ": /Particles", true);
  if (ghosts) {
    *ghosts = h5::exists(f.get(), "Ghosts") ? read_particles(f.get(), "Ghosts", name) : Particles{};
    validate_particles(*ghosts, name + ": /Ghosts", false);
  }
  return p;
}

std::filesystem::path resolve_checkpoint(const std::filesystem::path& arg) {
  std::error_code ec;
  if (!std::filesystem::exists(arg, ec))
    throw InputError(fmt::format("--restart {}: no such file or directory", arg.string()));
  if (!std::filesystem::is_directory(arg, ec)) return arg;
  std::filesystem::path dir = arg;
  if (std::filesystem::is_directory(arg / "checkpoints", ec)) dir = arg / "checkpoints";
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string fname = e.path().filename().string();
    if (fname.starts_with("checkpoint_") && fname.ends_with(".hdf5")) found.push_back(e.path());
  }
  if (found.empty())
    throw InputError(
        fmt::format("--restart {}: no checkpoint_*.hdf5 found in {}", arg.string(), dir.string()));
  // Zero-padded step numbers sort lexicographically.
  std::sort(found.begin(), found.end());
  return found.back();
}

}  // namespace multizoom::io
