#include "multizoom/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "h5.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/version.hpp"

namespace multizoom::io {

namespace {

void write_particles(hid_t file, const char* group, const Particles& p) {
  h5::Handle g = h5::create_group(file, group);
  const hsize_t n = p.size();
  for (const auto& fld : kDoubleFields)
    h5::write_doubles(g.get(), fld.name, (p.*fld.member).data(), n, 1);
  h5::write_u64(g.get(), "id", p.id.data(), n);
  h5::write_u64(g.get(), "parent_id", p.parent_id.data(), n);
  h5::write_u8(g.get(), "type", p.type.data(), n);
  h5::write_u8(g.get(), "phase", p.phase.data(), n);
}

Particles read_particles(hid_t file, const char* group, const std::string& name) {
  h5::Handle g = h5::open_group(file, group);
  const std::string pw = fmt::format("{}: /{}", name, group);
  Particles p;
  for (const auto& fld : kDoubleFields) p.*fld.member = h5::read_doubles(g.get(), fld.name, pw);
  p.id = h5::read_u64(g.get(), "id", pw);
  // Absent in checkpoints of versions before zoom splitting: no parents.
  p.parent_id = h5::exists(g.get(), "parent_id") ? h5::read_u64(g.get(), "parent_id", pw)
                                                 : std::vector<std::uint64_t>(p.id.size(), 0);
  p.type = h5::read_u8(g.get(), "type", pw);
  p.phase = h5::read_u8(g.get(), "phase", pw);
  for (const auto& fld : kDoubleFields)
    if ((p.*fld.member).size() != p.id.size())
      throw InputError(fmt::format("{}/{}: length differs from /{}/id", pw, fld.name, group));
  if (p.type.size() != p.id.size() || p.phase.size() != p.id.size() ||
      p.parent_id.size() != p.id.size())
    throw InputError(
        fmt::format("{}/type, phase, parent_id: length differs from /{}/id", pw, group));
  return p;
}

// Checks a checkpoint's particles as strictly as ICs: at least one (for the particles), finite
// state, positive masses, known types and phases, unique IDs, non-negative gas fields.
void validate_particles(const Particles& p, const std::string& where, bool need_particles) {
  if (need_particles && p.size() == 0)
    throw InputError(fmt::format("{}: holds no particles", where));
  for (const auto& fld : kDoubleFields)
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!std::isfinite((p.*fld.member)[i]))
        throw InputError(fmt::format("{}/{}: non-finite value {} of particle ID {}", where,
                                     fld.name, (p.*fld.member)[i], p.id[i]));
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.mass[i] > 0))
      throw InputError(fmt::format("{}/mass: mass {} of particle ID {} is not positive", where,
                                   p.mass[i], p.id[i]));
    if (p.type[i] >= kNumTypes)
      throw InputError(fmt::format("{}/type: type {} of particle ID {} is not 0..{}", where,
                                   p.type[i], p.id[i], kNumTypes - 1));
    if (p.phase[i] > 1)
      throw InputError(fmt::format("{}/phase: phase {} of particle ID {} is not 0 or 1", where,
                                   p.phase[i], p.id[i]));
    if (p.u[i] < 0 || p.rho[i] < 0 || p.hsml[i] < 0)
      throw InputError(
          fmt::format("{}: particle ID {} has a negative u, rho or hsml", where, p.id[i]));
  }
  std::vector<std::uint64_t> sorted = p.id;
  std::sort(sorted.begin(), sorted.end());
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw InputError(fmt::format("{}/id: ID {} appears more than once", where, *dup));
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
