#include "multizoom/io/boundary.hpp"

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

constexpr int kLevel = 4;             // deflate level: fast, most of the gain
constexpr hsize_t kChunkRows = 4096;  // particle rows per chunk

template <class T>
void write_vec1(hid_t g, const char* name, const std::vector<T>& v, hid_t mem, hid_t ft) {
  h5::write_chunked(g, name, mem, ft, v.data(), {v.size()}, {kChunkRows}, kLevel);
}

// The table's record datasets of a concatenated set (fields of one dataset are its columns);
// `lean`: only the kInLeanRecord ones.
void write_record_fields(hid_t g, const Particles& all, bool lean) {
  const std::size_t n = all.size();
  for (std::size_t k = 0; k < std::size(kFields); ++k) {
    const Field& fl = kFields[k];
    if (!(fl.use & kInRecord) || (lean && !(fl.use & kInLeanRecord)) || fl.component != 0) continue;
    const std::size_t c = static_cast<std::size_t>(fl.components);
    std::visit(
        [&](auto m) {
          using T = std::decay_t<decltype((all.*m)[0])>;
          std::vector<T> buf(c * n);
          for (std::size_t j = 0; j < c; ++j)
            std::visit(
                [&](auto mj) {
                  const auto& v = all.*mj;
                  for (std::size_t r = 0; r < n; ++r) buf[c * r + j] = static_cast<T>(v[r]);
                },
                kFields[k + j].member);
          hid_t mem = H5T_NATIVE_DOUBLE, file = H5T_IEEE_F64LE;
          if constexpr (std::is_same_v<T, std::uint64_t>)
            mem = H5T_NATIVE_UINT64, file = H5T_STD_U64LE;
          if constexpr (std::is_same_v<T, std::uint8_t>)
            mem = H5T_NATIVE_UINT8, file = H5T_STD_U8LE;
          if (c == 1)
            h5::write_chunked(g, fl.dataset, mem, file, buf.data(), {n}, {kChunkRows}, kLevel);
          else
            h5::write_chunked(g, fl.dataset, mem, file, buf.data(), {n, c}, {kChunkRows, c},
                              kLevel);
        },
        fl.member);
  }
}

// Concatenates the particle sets of the steps into one group with per-step offsets.
// `lean`: only what gravity and splitting need (positions, velocities, masses, densities, IDs,
// types), as for the near sources.
void write_sets(hid_t file, const char* group, std::span<const BoundaryStep> steps,
                Particles BoundaryStep::*set, std::vector<double> BoundaryStep::*grad,
                bool lean = false) {
  Particles all;
  std::vector<double> grads;
  std::vector<std::uint64_t> offsets{0};
  for (const auto& s : steps) {
    const Particles& p = s.*set;
    if (grad && (s.*grad).size() != 6 * p.size())
      throw RunError(fmt::format("boundary step {}: {} gradients for {} particles", s.step,
                                 (s.*grad).size() / 6, p.size()));
    append(all, p);
    if (grad) grads.insert(grads.end(), (s.*grad).begin(), (s.*grad).end());
    offsets.push_back(offsets.back() + p.size());
  }
  h5::Handle g = h5::create_group(file, group);
  write_vec1(g.get(), "Offsets", offsets, H5T_NATIVE_UINT64, H5T_STD_U64LE);
  write_record_fields(g.get(), all, lean);
  if (grad)
    h5::write_chunked(g.get(), "Gradients", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, grads.data(),
                      {all.size(), 6}, {kChunkRows, 6}, kLevel);
}

void read_sets(hid_t file, const char* group, const std::string& name,
               std::vector<BoundaryStep>& steps, Particles BoundaryStep::*set,
               std::vector<double> BoundaryStep::*grad, bool lean = false) {
  if (!h5::exists(file, group))
    throw InputError(fmt::format("{}: group /{} is missing", name, group));
  h5::Handle g = h5::open_group(file, group);
  const std::string what = fmt::format("{}: /{}", name, group);
  const auto off = h5::read_u64(g.get(), "Offsets", what);
  if (off.size() != steps.size() + 1 || off.front() != 0 || !std::is_sorted(off.begin(), off.end()))
    throw InputError(fmt::format("{}/Offsets: expected {} non-decreasing offsets from 0", what,
                                 steps.size() + 1));
  const std::size_t n = off.back();
  auto vec = [&](const char* ds, std::size_t cols) {
    auto v = h5::read_doubles(g.get(), ds, what);
    if (v.size() != n * cols)
      throw InputError(fmt::format("{}/{}: {} values, expected {}", what, ds, v.size(), n * cols));
    for (double x : v)
      if (!std::isfinite(x)) throw InputError(fmt::format("{}/{}: non-finite value", what, ds));
    return v;
  };
  // Every record field of the table, read into one set; a lean set (the near sources) has only
  // the kInLeanRecord fields: the others read as zero.
  Particles all;
  all.resize(n);
  // A dataset of several columns (Coordinates: x, y, z) is read once, at its first column.
  std::string cached;
  std::vector<double> cached_raw;
  for_each_field(all, [&](auto& v, const Field& f) {
    if (!(f.use & kInRecord) || (lean && !(f.use & kInLeanRecord))) return;
    const std::size_t c = static_cast<std::size_t>(f.components);
    using T = std::decay_t<decltype(v[0])>;
    std::vector<T> local;
    const std::vector<T>* raw = &local;
    if constexpr (std::is_same_v<T, double>) {
      if (cached != f.dataset) {
        cached_raw = vec(f.dataset, c);
        cached = f.dataset;
      }
      raw = &cached_raw;
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      local = h5::read_u64(g.get(), f.dataset, what);
    } else {
      local = h5::read_u8(g.get(), f.dataset, what);
    }
    if (raw->size() != n * c)
      throw InputError(
          fmt::format("{}/{}: {} values, expected {}", what, f.dataset, raw->size(), n * c));
    for (std::size_t i = 0; i < n; ++i)
      v[i] = (*raw)[c * i + static_cast<std::size_t>(f.component)];
  });
  const auto gr = grad ? vec("Gradients", 6) : std::vector<double>{};
  for (std::size_t i = 0; i < n; ++i)
    if (all.type[i] >= kNumTypes || !(all.mass[i] > 0))
      throw InputError(fmt::format("{}: particle {} (ID {}) has type {} and mass {}", what, i,
                                   all.id[i], all.type[i], all.mass[i]));
  for (std::size_t s = 0; s < steps.size(); ++s) {
    Particles& p = steps[s].*set;
    const std::size_t b = off[s], e = off[s + 1];
    p.resize(e - b);
    for (std::size_t i = b; i < e; ++i) copy_row(p, i - b, all, i);
    if (grad)
      (steps[s].*grad)
          .assign(gr.begin() + static_cast<std::ptrdiff_t>(6 * b),
                  gr.begin() + static_cast<std::ptrdiff_t>(6 * e));
  }
}

}  // namespace

std::string boundary_file_name(std::uint64_t first_step) {
  return fmt::format("boundary_{:010d}.hdf5", first_step);
}

void write_boundary_file(const std::filesystem::path& file, const BoundaryHeader& h,
                         std::span<const BoundaryStep> steps) {
  if (steps.empty()) throw RunError(fmt::format("{}: no steps to write", file.string()));
  const std::string final_path = file.string();
  const std::string tmp = final_path + ".tmp";
  try {
    h5::Handle f = h5::create(tmp);
    {
      h5::Handle hd = h5::create_group(f.get(), "Header");
      const hid_t g = hd.get();
      h5::write_attr(g, "RegionLo", std::vector<double>(h.lo.begin(), h.lo.end()));
      h5::write_attr(g, "RegionSize", h.size);
      h5::write_attr(g, "GridNodes", static_cast<std::int64_t>(h.grid));
      h5::write_attr(g, "BoxSize", std::vector<double>(h.box.begin(), h.box.end()));
      h5::write_attr(g, "Periodic", static_cast<std::int64_t>(h.periodic));
      h5::write_attr(g, "Comoving", static_cast<std::int64_t>(h.comoving));
      h5::write_attr(g, "MeanDensity", h.mean_density);
      h5::write_attr(g, "ParentTimeStep", h.parent_dt);
      h5::write_attr(g, "ParentSoftening", h.parent_softening);
      h5::write_attr(g, "SourceShell", h.source_shell);
      h5::write_attr(g, "ParentConfiguration", h.parent_config);
      h5::write_attr(g, "CodeVersion", code_version());
      h5::write_attr(g, "UnitLength_in_cm", h.units.length_in_cm);
      h5::write_attr(g, "UnitMass_in_g", h.units.mass_in_g);
      h5::write_attr(g, "UnitVelocity_in_cm_per_s", h.units.velocity_in_cm_per_s);
      h5::write_attr(g, "GravityConstantInternal", h.units.G);
      h5::write_attr(g, "PhysicalUnits", static_cast<std::int64_t>(h.units.physical));
      h5::write_attr(g, "FirstStep", static_cast<std::int64_t>(steps.front().step));
      h5::write_attr(g, "NumSteps", static_cast<std::int64_t>(steps.size()));
      h5::write_attr(g, "Layout",
                     "Tidal/Acceleration [step, node, 3] float32, node = (i G + j) G + k at "
                     "RegionLo + (i, j, k) RegionSize / (G - 1); Inflow, Ghosts and Sources "
                     "(positions, velocities, masses, densities, IDs, types only): particle "
                     "datasets concatenated over steps, step s in rows Offsets[s]..Offsets[s+1]");
    }
    std::vector<std::uint64_t> step_no;
    std::vector<double> times;
    const std::size_t g3 = static_cast<std::size_t>(h.grid) * h.grid * h.grid;
    std::vector<float> tidal;
    tidal.reserve(3 * g3 * steps.size());
    for (const auto& s : steps) {
      if (s.tidal.size() != 3 * g3)
        throw RunError(fmt::format("{}: step {} has {} tidal values, expected {}", tmp, s.step,
                                   s.tidal.size(), 3 * g3));
      step_no.push_back(s.step);
      times.push_back(s.time);
      tidal.insert(tidal.end(), s.tidal.begin(), s.tidal.end());
    }
    {
      h5::Handle st = h5::create_group(f.get(), "Steps");
      h5::write_u64(st.get(), "Step", step_no.data(), step_no.size());
      h5::write_doubles(st.get(), "Time", times.data(), times.size(), 1);
      h5::Handle td = h5::create_group(f.get(), "Tidal");
      h5::write_chunked(td.get(), "Acceleration", H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, tidal.data(),
                        {steps.size(), g3, 3}, {1, g3, 3}, kLevel);
    }
    write_sets(f.get(), "Inflow", steps, &BoundaryStep::inflow, &BoundaryStep::inflow_grad);
    write_sets(f.get(), "Ghosts", steps, &BoundaryStep::ghosts, &BoundaryStep::ghost_grad);
    write_sets(f.get(), "Sources", steps, &BoundaryStep::sources, nullptr, true);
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

BoundaryHeader read_boundary_header(const std::filesystem::path& file,
                                    std::vector<std::uint64_t>* steps, std::vector<double>* times) {
  const std::string name = file.string();
  h5::Handle f = h5::open_read(name);
  if (!h5::exists(f.get(), "Header") || !h5::exists(f.get(), "Steps"))
    throw InputError(fmt::format(
        "{}: not a multizoom boundary file (groups /Header and /Steps expected)", name));
  h5::Handle hd = h5::open_group(f.get(), "Header");
  const std::string what = name + ": /Header";
  auto num = [&](const char* a) { return h5::read_attr_double(hd.get(), a, what); };
  BoundaryHeader h;
  const auto lo = h5::read_attr_doubles(hd.get(), "RegionLo", what);
  const auto box = h5::read_attr_doubles(hd.get(), "BoxSize", what);
  if (lo.size() != 3 || box.size() != 3)
    throw InputError(fmt::format("{}/RegionLo and BoxSize: 3 values each expected", what));
  for (int d = 0; d < 3; ++d) {
    h.lo[d] = lo[d];
    h.box[d] = box[d];
  }
  h.size = num("RegionSize");
  h.grid = static_cast<int>(num("GridNodes"));
  h.periodic = num("Periodic") != 0;
  h.comoving = num("Comoving") != 0;
  h.mean_density = num("MeanDensity");
  h.parent_dt = num("ParentTimeStep");
  h.parent_softening = num("ParentSoftening");
  h.source_shell = num("SourceShell");
  h.parent_config = h5::read_attr_string(hd.get(), "ParentConfiguration", what);
  h.code_version = h5::read_attr_string(hd.get(), "CodeVersion", what);
  h.units.length_in_cm = num("UnitLength_in_cm");
  h.units.mass_in_g = num("UnitMass_in_g");
  h.units.velocity_in_cm_per_s = num("UnitVelocity_in_cm_per_s");
  h.units.G = num("GravityConstantInternal");
  h.units.physical = num("PhysicalUnits") != 0;
  for (const auto& [key, v] :
       {std::pair{"ParentTimeStep", h.parent_dt}, std::pair{"RegionSize", h.size},
        std::pair{"ParentSoftening", h.parent_softening}, std::pair{"SourceShell", h.source_shell},
        std::pair{"MeanDensity", h.mean_density}, std::pair{"GravityConstantInternal", h.units.G}})
    if (!std::isfinite(v) || v < 0 || (v == 0 && std::string(key) == "ParentTimeStep"))
      throw InputError(fmt::format("{}/{}: {} is not a valid value", what, key, v));
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(h.lo[d]) || !std::isfinite(h.box[d]))
      throw InputError(fmt::format("{}/RegionLo, BoxSize: values must be finite", what));
  if (!(h.size > 0) || h.grid < 2 || h.grid > 1024 || !(h.mean_density >= 0))
    throw InputError(fmt::format(
        "{}: RegionSize {} must be positive, GridNodes {} in [2, 1024], MeanDensity {} >= 0", what,
        h.size, h.grid, h.mean_density));
  h5::Handle st = h5::open_group(f.get(), "Steps");
  auto s = h5::read_u64(st.get(), "Step", name + ": /Steps");
  auto t = h5::read_doubles(st.get(), "Time", name + ": /Steps");
  if (s.size() != t.size() || s.empty())
    throw InputError(
        fmt::format("{}: /Steps/Step and Time: equal, non-zero lengths expected", name));
  for (std::size_t i = 1; i < s.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(fmt::format("{}: /Steps/Time is not increasing at row {}", name, i));
  if (steps) *steps = std::move(s);
  if (times) *times = std::move(t);
  return h;
}

std::vector<BoundaryStep> read_boundary_steps(const std::filesystem::path& file) {
  std::vector<std::uint64_t> step_no;
  std::vector<double> times;
  const BoundaryHeader h = read_boundary_header(file, &step_no, &times);
  const std::string name = file.string();
  h5::Handle f = h5::open_read(name);
  std::vector<BoundaryStep> steps(step_no.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    steps[i].step = step_no[i];
    steps[i].time = times[i];
  }
  if (!h5::exists(f.get(), "Tidal"))
    throw InputError(fmt::format("{}: group /Tidal is missing", name));
  h5::Handle td = h5::open_group(f.get(), "Tidal");
  const auto tidal = h5::read_floats(td.get(), "Acceleration", name + ": /Tidal");
  const std::size_t per = 3 * static_cast<std::size_t>(h.grid) * h.grid * h.grid;
  if (tidal.size() != per * steps.size())
    throw InputError(
        fmt::format("{}: /Tidal/Acceleration holds {} values, expected {} ({} steps "
                    "of {}^3 nodes x 3)",
                    name, tidal.size(), per * steps.size(), steps.size(), h.grid));
  for (float v : tidal)
    if (!std::isfinite(v))
      throw InputError(fmt::format("{}: /Tidal/Acceleration has a non-finite value", name));
  for (std::size_t i = 0; i < steps.size(); ++i)
    steps[i].tidal.assign(tidal.begin() + static_cast<std::ptrdiff_t>(per * i),
                          tidal.begin() + static_cast<std::ptrdiff_t>(per * (i + 1)));
  read_sets(f.get(), "Inflow", name, steps, &BoundaryStep::inflow, &BoundaryStep::inflow_grad);
  read_sets(f.get(), "Ghosts", name, steps, &BoundaryStep::ghosts, &BoundaryStep::ghost_grad);
  read_sets(f.get(), "Sources", name, steps, &BoundaryStep::sources, nullptr, true);
  return steps;
}

std::vector<std::filesystem::path> list_boundary_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.starts_with("boundary_") && n.ends_with(".hdf5")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace multizoom::io
