#include "multizoom/io/snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>
#include <variant>

#include "h5.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/core/version.hpp"

namespace multizoom::io {

namespace {

std::string group_name(int t) {
  return fmt::format("PartType{}", t);
}

// Reads a header array of up to kNumTypes entries (GADGET-4 writes one per compiled type).
template <class T, class Reader>
std::array<T, kNumTypes> header_array(hid_t header, const std::string& name,
                                      const std::string& file, Reader read, bool required) {
  std::array<T, kNumTypes> out{};
  if (!h5::has_attribute(header, name)) {
    if (required)
      throw InputError(fmt::format("{}: /Header attribute '{}' is missing", file, name));
    return out;
  }
  const auto v = read(header, name, file + ": /Header");
  if (v.size() > static_cast<std::size_t>(kNumTypes))
    throw InputError(fmt::format("{}: /Header/{} has {} entries, at most {} expected", file, name,
                                 v.size(), kNumTypes));
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

void read_units(hid_t f, SnapshotInfo& info, const std::string& file) {
  for (const char* group : {"Units", "Parameters"}) {
    if (!h5::exists(f, group)) continue;
    h5::Handle g = h5::open_group(f, group);
    if (!h5::has_attribute(g.get(), "UnitLength_in_cm")) continue;
    const std::string what = fmt::format("{}: /{}", file, group);
    const double l = h5::read_attr_double(g.get(), "UnitLength_in_cm", what);
    const double m = h5::read_attr_double(g.get(), "UnitMass_in_g", what);
    const double v = h5::read_attr_double(g.get(), "UnitVelocity_in_cm_per_s", what);
    for (const auto& [name, x] : {std::pair{"UnitLength_in_cm", l}, std::pair{"UnitMass_in_g", m},
                                  std::pair{"UnitVelocity_in_cm_per_s", v}})
      if (!std::isfinite(x) || !(x > 0))
        throw InputError(fmt::format("{}/{}: {} must be a finite positive number", what, name, x));
    info.units = Units::from_cgs(l, m, v);
    if (h5::has_attribute(g.get(), "GravityConstantInternal")) {
      const double g_int = h5::read_attr_double(g.get(), "GravityConstantInternal", what);
      // GADGET-4 writes 0 when G is derived; multizoom writes the G actually used.
      if (g_int > 0 && std::abs(g_int / info.units.G - 1.0) > 1e-3)
        info.units = Units::idealised(g_int);
    }
    info.has_units = true;
    return;
  }
}

void require_finite(const std::vector<double>& v, const std::string& file, const std::string& ds,
                    std::size_t cols) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(fmt::format("{}: {} has a non-finite value ({}) at particle {}", file, ds,
                                   v[i], i / cols));
}

}  // namespace

Snapshot read_snapshot(const std::filesystem::path& path) {
  const std::string file = path.string();
  h5::Handle f = h5::open_read(file);
  if (!h5::exists(f.get(), "Header"))
    throw InputError(fmt::format("{}: group /Header is missing (not a GADGET-layout file)", file));
  h5::Handle header = h5::open_group(f.get(), "Header");
  Snapshot snap;
  SnapshotInfo& info = snap.info;
  const auto npart =
      header_array<std::uint64_t>(header.get(), "NumPart_ThisFile", file, h5::read_attr_u64, true);
  const auto ntotal =
      header_array<std::uint64_t>(header.get(), "NumPart_Total", file, h5::read_attr_u64, false);
  info.mass_table =
      header_array<double>(header.get(), "MassTable", file, h5::read_attr_doubles, false);
  if (h5::has_attribute(header.get(), "NumFilesPerSnapshot")) {
    const auto nf = h5::read_attr_doubles(header.get(), "NumFilesPerSnapshot", file + ": /Header");
    if (!nf.empty() && nf[0] != 1.0)
      throw InputError(
          fmt::format("{}: /Header/NumFilesPerSnapshot is {}; multi-file snapshots are "
                      "not supported, join them into one file",
                      file, nf[0]));
  }
  for (int t = 0; t < kNumTypes; ++t)
    if (ntotal[t] != 0 && ntotal[t] != npart[t])
      throw InputError(
          fmt::format("{}: /Header NumPart_Total[{}] = {} differs from NumPart_ThisFile "
                      "= {}",
                      file, t, ntotal[t], npart[t]));
  if (h5::has_attribute(header.get(), "Time"))
    info.time = h5::read_attr_double(header.get(), "Time", file + ": /Header");
  if (!std::isfinite(info.time))
    throw InputError(fmt::format("{}: /Header/Time {} is not finite", file, info.time));
  if (h5::has_attribute(header.get(), "Redshift"))
    info.redshift = h5::read_attr_double(header.get(), "Redshift", file + ": /Header");
  if (h5::has_attribute(header.get(), "BoxSize")) {
    const auto b = h5::read_attr_doubles(header.get(), "BoxSize", file + ": /Header");
    if (b.size() == 1)
      info.box = {b[0], b[0], b[0]};
    else if (b.size() == 3)
      info.box = {b[0], b[1], b[2]};
    else
      throw InputError(fmt::format("{}: /Header/BoxSize must have 1 or 3 entries", file));
    for (double v : info.box)
      if (!std::isfinite(v) || v < 0)
        throw InputError(fmt::format("{}: /Header/BoxSize must be finite and >= 0", file));
  }
  read_units(f.get(), info, file);

  Particles& p = snap.particles;
  for (int t = 0; t < kNumTypes; ++t) {
    const std::uint64_t n = npart[t];
    const std::string g = group_name(t);
    if (n == 0) continue;
    if (!h5::exists(f.get(), g))
      throw InputError(fmt::format(
          "{}: /Header says {} particles of type {} but group /{} is missing", file, n, t, g));
    h5::Handle grp = h5::open_group(f.get(), g);
    const std::string what = fmt::format("{}: /{}", file, g);
    auto check_shape = [&](const std::string& ds, std::size_t cols) {
      const auto dims = h5::dataset_shape(grp.get(), ds, what);
      const bool ok = cols == 1 ? (dims.size() == 1 && dims[0] == n) ||
                                      (dims.size() == 2 && dims[0] == n && dims[1] == 1)
                                : dims.size() == 2 && dims[0] == n && dims[1] == cols;
      if (!ok) {
        std::vector<std::string> d;
        for (auto x : dims) d.push_back(std::to_string(x));
        throw InputError(fmt::format("{}/{}: shape ({}) does not match {} particles x {}", what, ds,
                                     fmt::join(d, ", "), n, cols));
      }
    };
    check_shape("Coordinates", 3);
    check_shape("Velocities", 3);
    check_shape("ParticleIDs", 1);
    const auto pos = h5::read_doubles(grp.get(), "Coordinates", what);
    const auto vel = h5::read_doubles(grp.get(), "Velocities", what);
    const auto ids = h5::read_u64(grp.get(), "ParticleIDs", what);
    require_finite(pos, file, "/" + g + "/Coordinates", 3);
    require_finite(vel, file, "/" + g + "/Velocities", 3);
    std::vector<double> mass;
    if (h5::exists(grp.get(), "Masses")) {
      check_shape("Masses", 1);
      mass = h5::read_doubles(grp.get(), "Masses", what);
      require_finite(mass, file, "/" + g + "/Masses", 1);
    } else {
      if (!(info.mass_table[t] > 0))
        throw InputError(
            fmt::format("{}/Masses: dataset is missing and /Header/MassTable[{}] is {}", what, t,
                        info.mass_table[t]));
      mass.assign(n, info.mass_table[t]);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!(mass[i] > 0))
        throw InputError(fmt::format("{}/Masses: mass {} of particle {} (ID {}) is not positive",
                                     what, mass[i], i, ids[i]));
    const std::size_t first = p.size();
    for (std::size_t i = 0; i < n; ++i)
      p.push_back(static_cast<std::uint8_t>(t), ids[i], mass[i],
                  {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]},
                  {vel[3 * i], vel[3 * i + 1], vel[3 * i + 2]});
    // The table's optional snapshot fields this type carries (ParentIDs, the gas fields, ...):
    // each checked against the field's range where present, zero where absent.
    for_each_field(p, [&](auto& dst, const Field& fl) {
      if (!(fl.use & kInSnapshot) || (fl.use & kGravityOutput) || !(fl.types & type_bit(t))) return;
      const std::string ds = fl.dataset;
      if (ds == "Coordinates" || ds == "Velocities" || ds == "ParticleIDs" || ds == "Masses")
        return;                       // read above
      if (fl.use & kDerived) return;  // recomputed at each output, never read back
      if (!h5::exists(grp.get(), ds)) return;
      check_shape(ds, static_cast<std::size_t>(fl.components));
      using T = std::decay_t<decltype(dst[0])>;
      std::vector<T> v;
      if constexpr (std::is_same_v<T, double>) {
        v = h5::read_doubles(grp.get(), ds, what);
        require_finite(v, file, "/" + g + "/" + ds, static_cast<std::size_t>(fl.components));
      } else if constexpr (std::is_same_v<T, std::uint64_t>) {
        v = h5::read_u64(grp.get(), ds, what);
      } else {
        v = h5::read_u8(grp.get(), ds, what);
      }
      const std::size_t c = static_cast<std::size_t>(fl.components);
      for (std::size_t i = 0; i < n; ++i) {
        const T x = v[c * i + static_cast<std::size_t>(fl.component)];
        if (static_cast<double>(x) < fl.lo || static_cast<double>(x) > fl.hi)
          throw InputError(fmt::format(
              "{}/{}: value {} of particle {} (ID {}) is outside the valid range [{}, {}]{}", what,
              ds, static_cast<double>(x), i, ids[i], fl.lo, fl.hi,
              ds == "Phase" ? " (0 warm, 1 cold)" : ""));
        dst[first + i] = x;
      }
    });
  }
  // Unique IDs across all types.
  std::vector<std::uint64_t> sorted = p.id;
  std::sort(sorted.begin(), sorted.end());
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw InputError(
        fmt::format("{}: ParticleIDs are not unique (ID {} appears more than once)", file, *dup));
  return snap;
}

void check_inside_box(Particles& p, const std::array<double, 3>& box, const std::string& file) {
  std::vector<double>* coord[3] = {&p.x, &p.y, &p.z};
  for (int d = 0; d < 3; ++d) {
    auto& c = *coord[d];
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] == box[d]) c[i] = 0.0;
      if (!(c[i] >= 0.0 && c[i] < box[d]))
        throw InputError(
            fmt::format("{}: /PartType{}/Coordinates: particle ID {} at {} = {} lies "
                        "outside the periodic box [0, {})",
                        file, p.type[i], p.id[i], "xyz"[d], c[i], box[d]));
    }
  }
}

namespace {

void write_header_and_units(hid_t f, const Particles& p, const WriteInfo& info) {
  h5::Handle header = h5::create_group(f, "Header");
  const auto counts = p.count_by_type();
  std::vector<std::uint64_t> n(counts.begin(), counts.end());
  h5::write_attr_u64(header.get(), "NumPart_ThisFile", n);
  h5::write_attr_u64(header.get(), "NumPart_Total", n);
  h5::write_attr_u64(header.get(), "NumPart_Total_HighWord",
                     std::vector<std::uint64_t>(kNumTypes, 0));
  h5::write_attr(header.get(), "MassTable", std::vector<double>(kNumTypes, 0.0));
  const bool cube = info.box[0] == info.box[1] && info.box[1] == info.box[2];
  if (cube)
    h5::write_attr(header.get(), "BoxSize", info.box[0]);
  else
    h5::write_attr(header.get(), "BoxSize", std::vector<double>(info.box.begin(), info.box.end()));
  h5::write_attr(header.get(), "Time", info.time);
  h5::write_attr(header.get(), "Redshift", info.redshift);
  h5::write_attr_i32(header.get(), "NumFilesPerSnapshot", {1});
  h5::write_attr(header.get(), "Flag_DoublePrecision", std::int64_t{1});
  for (const auto& [name, value] : info.header_numbers) h5::write_attr(header.get(), name, value);

  for (const char* name : {"Parameters", "Units"}) {
    h5::Handle g = h5::create_group(f, name);
    h5::write_attr(g.get(), "UnitLength_in_cm", info.units.length_in_cm);
    h5::write_attr(g.get(), "UnitMass_in_g", info.units.mass_in_g);
    h5::write_attr(g.get(), "UnitVelocity_in_cm_per_s", info.units.velocity_in_cm_per_s);
    h5::write_attr(g.get(), "UnitTime_in_s", info.units.time_in_s());
    h5::write_attr(g.get(), "GravityConstantInternal", info.units.G);
    h5::write_attr(g.get(), "UnitSystem",
                   std::string(info.units.physical ? "physical" : "idealised"));
    if (std::string(name) == "Units") continue;
    h5::write_attr(g.get(), "Code", std::string("multizoom"));
    h5::write_attr(g.get(), "CodeVersion", code_version());
    for (const auto& [k, v] : info.numbers) h5::write_attr(g.get(), k, v);
    for (const auto& [k, v] : info.strings) h5::write_attr(g.get(), k, v);
  }
}

// Indices of particles of type t in memory order.
std::vector<std::size_t> indices_of_type(const Particles& p, int t) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == t) idx.push_back(i);
  return idx;
}

void gather3(const std::vector<std::size_t>& idx, const std::vector<double>& a,
             const std::vector<double>& b, const std::vector<double>& c, std::vector<double>& out) {
  out.resize(3 * idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    out[3 * k] = a[idx[k]];
    out[3 * k + 1] = b[idx[k]];
    out[3 * k + 2] = c[idx[k]];
  }
}

template <class T>
void gather1(const std::vector<std::size_t>& idx, const std::vector<T>& a, std::vector<T>& out) {
  out.resize(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) out[k] = a[idx[k]];
}

// The table's snapshot datasets of type t (fields of the same dataset are its columns), in table
// order: gravity fields only when `with_gravity`, kIfNonZero fields only when some value is not 0.
void write_fields(hid_t g, const Particles& p, const std::vector<std::size_t>& idx, int t,
                  bool with_gravity, const std::vector<std::string>& always) {
  const hsize_t n = idx.size();
  std::vector<double> buf;
  std::vector<std::uint64_t> ids;
  std::vector<std::uint8_t> bytes;
  for (std::size_t k = 0; k < std::size(kFields); ++k) {
    const Field& fl = kFields[k];
    if (!(fl.use & kInSnapshot) || !(fl.types & type_bit(t)) || fl.component != 0) continue;
    if ((fl.use & kGravityOutput) && !with_gravity) continue;
    const std::size_t c = static_cast<std::size_t>(fl.components);
    auto gather = [&](auto& out) {
      out.assign(c * n, 0);
      for (std::size_t j = 0; j < c; ++j)
        std::visit(
            [&](auto m) {
              const auto& v = p.*m;
              for (std::size_t r = 0; r < n; ++r)
                out[c * r + j] = static_cast<std::decay_t<decltype(out[0])>>(v[idx[r]]);
            },
            kFields[k + j].member);
    };
    const bool forced = std::find(always.begin(), always.end(), fl.dataset) != always.end();
    auto nonzero = [&](const auto& v) {
      return !(fl.use & kIfNonZero) || forced ||
             std::any_of(v.begin(), v.end(), [](auto x) { return x != 0; });
    };
    if (std::holds_alternative<std::vector<double> Particles::*>(fl.member)) {
      gather(buf);
      if (nonzero(buf)) h5::write_doubles(g, fl.dataset, buf.data(), n, c);
    } else if (std::holds_alternative<std::vector<std::uint64_t> Particles::*>(fl.member)) {
      gather(ids);
      if (nonzero(ids)) h5::write_u64(g, fl.dataset, ids.data(), n);
    } else {
      gather(bytes);
      if (nonzero(bytes)) h5::write_u8(g, fl.dataset, bytes.data(), n);
    }
  }
}

template <class Body>
void write_atomically(const std::filesystem::path& file, Body body) {
  const std::string final_path = file.string();
  const std::string tmp = final_path + ".tmp";
  try {
    h5::Handle f = h5::create(tmp);
    body(f.get());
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

}  // namespace

void write_snapshot(const std::filesystem::path& file, const Particles& p, const WriteInfo& info) {
  write_atomically(file, [&](hid_t f) {
    write_header_and_units(f, p, info);
    for (int t = 0; t < kNumTypes; ++t) {
      const auto idx = indices_of_type(p, t);
      if (idx.empty()) continue;
      h5::Handle g = h5::create_group(f, group_name(t));
      write_fields(g.get(), p, idx, t, info.with_gravity, info.always);
    }
    for (const ExtraGroup& e : info.extra) {
      h5::Handle g = h5::create_group(f, e.group);
      h5::write_doubles(g.get(), e.dataset, e.data.data(), e.rows, e.cols);
      for (const auto& [name, v] : e.attributes) h5::write_attr(g.get(), name, v);
    }
  });
}

ExtraGroup read_extra_group(const std::filesystem::path& file, const std::string& group,
                            const std::string& dataset,
                            const std::vector<std::string>& attributes) {
  const std::string path = file.string();
  h5::Handle f = h5::open_read(path);
  if (!h5::exists(f.get(), group))
    throw InputError(fmt::format("{}: group /{} missing", path, group));
  h5::Handle g = h5::open_group(f.get(), group);
  ExtraGroup e;
  e.group = group;
  e.dataset = dataset;
  const std::string what = fmt::format("{}: /{}/{}", path, group, dataset);
  if (!h5::exists(g.get(), dataset)) throw InputError(what + " missing");
  const auto shape = h5::dataset_shape(g.get(), dataset, what);
  if (shape.size() != 2) throw InputError(what + ": expected a 2-D dataset");
  e.rows = shape[0];
  e.cols = shape[1];
  e.data = h5::read_doubles(g.get(), dataset, what);
  for (const std::string& name : attributes) {
    const std::string aw = fmt::format("{}: /{} attribute {}", path, group, name);
    if (!h5::has_attribute(g.get(), name)) throw InputError(aw + " missing");
    e.attributes.push_back({name, h5::read_attr_doubles(g.get(), name, aw)});
  }
  return e;
}

void write_accelerations(const std::filesystem::path& file, const Particles& p,
                         const WriteInfo& info) {
  write_atomically(file, [&](hid_t f) {
    write_header_and_units(f, p, info);
    std::vector<double> buf;
    std::vector<std::uint64_t> ids;
    for (int t = 0; t < kNumTypes; ++t) {
      const auto idx = indices_of_type(p, t);
      if (idx.empty()) continue;
      h5::Handle g = h5::create_group(f, group_name(t));
      const hsize_t n = idx.size();
      gather1(idx, p.id, ids);
      h5::write_u64(g.get(), "ParticleIDs", ids.data(), n);
      gather3(idx, p.ax, p.ay, p.az, buf);
      h5::write_doubles(g.get(), "Acceleration", buf.data(), n, 3);
      gather1(idx, p.pot, buf);
      h5::write_doubles(g.get(), "Potential", buf.data(), n, 1);
    }
  });
}

}  // namespace multizoom::io
