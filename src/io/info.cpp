#include <fmt/format.h>

#include "h5.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/io/boundary.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::io {

namespace {

struct Walk {
  std::string out;
};

std::string attr_text(hid_t obj, const char* name) {
  h5::Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  h5::Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) == H5T_STRING) {
    std::string s = h5::read_attr_string(obj, name, "");
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    for (auto& c : s)
      if (c == '\n') c = ' ';
    return "'" + s + "'";
  }
  const auto v = h5::read_attr_doubles(obj, name, "");
  if (v.size() == 1) return fmt::format("{:.10g}", v[0]);
  return fmt::format("[{:.10g}]", fmt::join(v, ", "));
}

herr_t visit_attr(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto* w = static_cast<Walk*>(data);
  try {
    w->out += fmt::format("    @{} = {}\n", name, attr_text(obj, name));
  } catch (const std::exception&) {
    w->out += fmt::format("    @{} (unreadable)\n", name);
  }
  return 0;
}

herr_t visit_obj(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* w = static_cast<Walk*>(data);
  if (std::string(name) == ".") return 0;
  if (info->type == H5O_TYPE_GROUP) {
    w->out += fmt::format("  /{}/\n", name);
    h5::Handle g(H5Gopen2(root, name, H5P_DEFAULT), H5Gclose);
    hsize_t idx = 0;
    const std::string n(name);
    if (n == "Header" || n == "State" || n == "Units" || n == "Parameters" || n == "Config")
      H5Aiterate2(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, visit_attr, data);
  } else if (info->type == H5O_TYPE_DATASET) {
    h5::Handle d(H5Dopen2(root, name, H5P_DEFAULT), H5Dclose);
    h5::Handle space(H5Dget_space(d.get()), H5Sclose);
    h5::Handle type(H5Dget_type(d.get()), H5Tclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> dims(rank > 0 ? rank : 0);
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    const char* kind = H5Tget_class(type.get()) == H5T_FLOAT     ? "float"
                       : H5Tget_sign(type.get()) == H5T_SGN_NONE ? "uint"
                                                                 : "int";
    w->out += fmt::format("  /{}  ({}) {}{}\n", name, fmt::join(dims, " x "), kind,
                          8 * H5Tget_size(type.get()));
  }
  return 0;
}

}  // namespace

std::string describe_file(const std::filesystem::path& file) {
  h5::Handle f = h5::open_read(file.string());
  Walk w;
  w.out = fmt::format("{}\n", file.string());
  const bool boundary = h5::exists(f.get(), "Header") && h5::exists(f.get(), "Inflow") &&
                        h5::has_attribute(h5::open_group(f.get(), "Header").get(), "RegionLo");
  if (boundary) {
    // A zoom boundary record: its header, checked as the replay reads it.
    std::vector<double> times;
    const BoundaryHeader h = read_boundary_header(file, nullptr, &times);
    w.out += fmt::format(
        "  boundary record: region [{:.10g}] + {:.10g}, tidal grid {}^3, {} steps (times {:.10g} "
        "to {:.10g}), parent step {:.10g}, {}{}\n",
        fmt::join(h.lo, ", "), h.size, h.grid, times.size(), times.empty() ? 0.0 : times.front(),
        times.empty() ? 0.0 : times.back(), h.parent_dt, h.periodic ? "periodic" : "open",
        h.comoving ? ", comoving" : "");
  } else if (h5::exists(f.get(), "Header")) {
    // Validate like a run would, and summarise.
    const Snapshot s = read_snapshot(file);
    const auto c = s.particles.count_by_type();
    double mtot = 0;
    for (double m : s.particles.mass) mtot += m;
    w.out +=
        fmt::format("  snapshot: {} particles (types 0..5: {}), total mass {:.10g}, time {:.10g}\n",
                    s.particles.size(), fmt::join(c, " "), mtot, s.info.time);
    w.out += fmt::format("  box: [{:.10g}], units: {}\n", fmt::join(s.info.box, ", "),
                         s.info.has_units ? s.info.units.describe() : std::string("not recorded"));
  }
  H5Ovisit2(f.get(), H5_INDEX_NAME, H5_ITER_INC, visit_obj, &w, H5O_INFO_BASIC);
  return w.out;
}

}  // namespace multizoom::io
