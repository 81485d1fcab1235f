#include "multizoom/zoom/replay.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/gravity/direct.hpp"

namespace multizoom::zoom {

namespace {

// The parent's configuration without what a restart of the same run may change (its end, outputs,
// checkpoints, threads and diagnostics): equal for every file of one parent run.
std::string parent_identity(const std::string& config_yaml) {
  YAML::Node n;
  try {
    n = YAML::Load(config_yaml);
  } catch (const YAML::Exception&) {
    return config_yaml;
  }
  if (!n.IsMap()) return config_yaml;
  for (const char* k : {"output", "checkpoint", "threads", "diagnostics"}) n.remove(k);
  if (n["time"] && n["time"].IsMap()) n["time"].remove("end");
  YAML::Emitter em;
  em << n;
  return em.c_str();
}

// What differs between the headers of two boundary files beyond region and grid (empty: none).
std::string different_parent(const io::BoundaryHeader& a, const io::BoundaryHeader& b) {
  if (a.units.G != b.units.G || a.units.length_in_cm != b.units.length_in_cm ||
      a.units.mass_in_g != b.units.mass_in_g ||
      a.units.velocity_in_cm_per_s != b.units.velocity_in_cm_per_s ||
      a.units.physical != b.units.physical)
    return "the parent's unit system or G";
  if (a.comoving != b.comoving || a.periodic != b.periodic || a.box != b.box)
    return "the parent's cosmology or box";
  if (a.parent_dt != b.parent_dt || a.parent_softening != b.parent_softening ||
      a.source_shell != b.source_shell || a.mean_density != b.mean_density)
    return "the parent's time step, softening, source shell or mean density";
  if (parent_identity(a.parent_config) != parent_identity(b.parent_config))
    return "the parent's configuration";
  return "";
}

}  // namespace

Replay::~Replay() = default;

Replay::Replay(const ReplayParams& prm, const gravity::Params& gp) : prm_(prm) {
  const double G = gp.G;
  files_ = io::list_boundary_files(prm.dir);
  if (files_.empty())
    throw InputError(
        fmt::format("replay.dir: {}: no boundary_*.hdf5 files (run the parent with a "
                    "record section first)",
                    prm.dir.string()));
  std::uint64_t last_step = 0;
  for (std::size_t f = 0; f < files_.size(); ++f) {
    std::vector<std::uint64_t> steps;
    std::vector<double> times;
    io::BoundaryHeader h = io::read_boundary_header(files_[f], &steps, &times);
    if (f == 0) {
      header_ = h;
    } else if (h.lo != header_.lo || h.size != header_.size || h.grid != header_.grid) {
      throw InputError(
          fmt::format("{}: region or grid differs from {} (files of two recordings "
                      "in one folder?)",
                      files_[f].string(), files_[0].string()));
    } else if (const std::string why = different_parent(h, header_); !why.empty()) {
      throw InputError(
          fmt::format("{}: {} differs from {} (files of two parent runs in one "
                      "folder?)",
                      files_[f].string(), why, files_[0].string()));
    }
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (!times_.empty() && (steps[i] != last_step + 1 || !(times[i] > times_.back())))
        throw InputError(
            fmt::format("{}: step {} at time {} does not follow step {} at time {} "
                        "(a missing or stale boundary file?)",
                        files_[f].string(), steps[i], times[i], last_step, times_.back()));
      last_step = steps[i];
      times_.push_back(times[i]);
      file_of_.push_back(f);
      index_in_.push_back(i);
    }
  }
  region_ = Region{header_.lo, header_.size};
  split_.refine = prm.refine;
  split_.dispersion = prm.inflow_dispersion;
  split_.G = G;
  split_.dm_density = header_.mean_density;
  split_.seed = prm.seed;
  gravity::Params np = gp;
  if (!prm.source_child_softening) np.softening = header_.parent_softening;
  np.enabled = true;
  near_solver_ = gravity::make_solver(np);
  if (gp.box > 0) box_ = {gp.box, gp.box, gp.box};
}

void Replay::add_external(double t, const double* x, const double* y, const double* z,
                          std::size_t n, double* ax, double* ay, double* az) {
  add_tidal(t, x, y, z, n, ax, ay, az);
  if (!(header_.source_shell > 0) || n == 0) return;
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  std::size_t k0 = static_cast<std::size_t>(
      std::upper_bound(times_.begin(), times_.end(), t + tol) - times_.begin());
  k0 = k0 == 0 ? 0 : k0 - 1;
  const Particles& s = sources(k0);
  if (s.size() == 0) return;
  // Positions drifted from the record at their recorded velocities (momenta in comoving runs).
  const double dt = drift_ ? drift_(times_[k0], t) : t - times_[k0];
  sx_.resize(s.size());
  sy_.resize(s.size());
  sz_.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    double q[3] = {s.x[i] + dt * s.vx[i], s.y[i] + dt * s.vy[i], s.z[i] + dt * s.vz[i]};
    for (int d = 0; d < 3; ++d)
      if (box_[d] > 0) q[d] -= box_[d] * std::floor(q[d] / box_[d]);
    sx_[i] = q[0];
    sy_[i] = q[1];
    sz_[i] = q[2];
  }
  bx_.assign(n, 0.0);
  by_.assign(n, 0.0);
  bz_.assign(n, 0.0);
  bp_.assign(n, 0.0);
  gravity::Sources src{sx_.data(), sy_.data(), sz_.data(), s.mass.data(), s.size()};
  gravity::Targets tg{x, y, z, bx_.data(), by_.data(), bz_.data(), bp_.data(), n, false, false};
  near_solver_->compute(src, tg);
  for (std::size_t i = 0; i < n; ++i) {
    ax[i] += bx_[i];
    ay[i] += by_[i];
    az[i] += bz_[i];
  }
}

const Particles& Replay::sources(std::size_t k) {
  if (split_k_ != k) {
    // The record also holds the particles inside within their own volume's side of a face:
    // unsplit they are the child's own matter and are left out; split, the children outside of
    // both kinds tile the outside of every face (as the ghosts). The same stream at every record
    // keeps each source's children in the same arrangement; children move with their parent (its
    // recorded velocity); IDs are not used.
    if (!prm_.split_sources || prm_.refine == 1) {
      split_src_ = step(k).sources;
    } else {
      std::uint64_t id = 0;
      split_src_ = split_particles(step(k).sources, {}, split_, 0, false, id);
    }
    keep_if(split_src_, [&](std::size_t i) {
      return !region_.contains(split_src_.x[i], split_src_.y[i], split_src_.z[i]);
    });
    split_k_ = k;
  }
  return split_src_;
}

std::optional<std::size_t> Replay::record_at(double t, double tol) const {
  auto it = std::lower_bound(times_.begin(), times_.end(), t - tol);
  if (it != times_.end() && std::abs(*it - t) <= tol)
    return static_cast<std::size_t>(it - times_.begin());
  return std::nullopt;
}

const io::BoundaryStep& Replay::step(std::size_t k) {
  const std::size_t f = file_of_.at(k);
  auto it = cache_.find(f);
  if (it == cache_.end()) {
    if (cache_order_.size() >= 3) {
      cache_.erase(cache_order_.front());
      cache_order_.erase(cache_order_.begin());
    }
    it = cache_.emplace(f, io::read_boundary_steps(files_[f])).first;
    cache_order_.push_back(f);
  }
  return it->second.at(index_in_[k]);
}

void Replay::add_tidal(double t, const double* x, const double* y, const double* z, std::size_t n,
                       double* ax, double* ay, double* az) {
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  if (t < times_.front() - tol || t > times_.back() + tol)
    throw RunError(fmt::format("replay: time {} lies outside the recorded times [{}, {}] of {}", t,
                               times_.front(), times_.back(), prm_.dir.string()));
  // Records k0 (at or before t) and k1 = k0 + 1, weight w of k1.
  std::size_t k0 = static_cast<std::size_t>(
      std::upper_bound(times_.begin(), times_.end(), t + tol) - times_.begin());
  k0 = k0 == 0 ? 0 : k0 - 1;
  double w = 0;
  if (prm_.interpolation == TimeInterpolation::Linear && k0 + 1 < times_.size())
    w = std::clamp((t - times_[k0]) / (times_[k0 + 1] - times_[k0]), 0.0, 1.0);
  const float* f0 = step(k0).tidal.data();
  const float* f1 = w > 0 ? step(k0 + 1).tidal.data() : nullptr;
  const int g = header_.grid;
  const Region r = region_;
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
  const auto interp = prm_.cubic ? interpolate_cubic_add : interpolate_add;
#pragma omp parallel for schedule(static) if (sn > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    double a[3] = {0, 0, 0};
    interp(f0, g, r, x[i], y[i], z[i], 1.0 - w, a);
    if (f1) interp(f1, g, r, x[i], y[i], z[i], w, a);
    ax[i] += a[0];
    ay[i] += a[1];
    az[i] += a[2];
  }
}

Particles Replay::ghosts(std::size_t k) {
  const auto& s = step(k);
  // Ghost children get IDs of their own range (they are never written to snapshots); the same
  // stream at every record keeps each ghost's children in the same arrangement.
  std::uint64_t gid = std::uint64_t{1} << 62;
  Particles g = split_particles(s.ghosts, s.ghost_grad, split_, 0, false, gid);
  // Children that fall inside the region are dropped: the region's own particles represent it
  // (a parent ghost within a quarter of its spacing of a face would otherwise double the mass
  // there).
  keep_if(g, [&](std::size_t i) { return !region_.contains(g.x[i], g.y[i], g.z[i]); });
  return g;
}

Particles Replay::inflow(std::size_t k, std::uint64_t& next_id, FlowTotals& totals) {
  const auto& s = step(k);
  if (s.inflow.size() == 0) return {};
  Particles add = split_particles(s.inflow, s.inflow_grad, split_, s.step, true, next_id);
  // Children spread beyond the faces are put back just inside.
  for (std::size_t i = 0; i < add.size(); ++i) {
    double* c[3] = {&add.x[i], &add.y[i], &add.z[i]};
    for (int d = 0; d < 3; ++d) {
      const double lo = region_.lo[d], hi = region_.lo[d] + region_.size;
      const double eps = 1e-9 * region_.size;
      *c[d] = std::clamp(*c[d], lo + eps, hi - eps);
    }
    totals.in_mass += add.mass[i];
  }
  totals.in_n += static_cast<double>(add.size());
  return add;
}

bool Replay::leaves(const Particles& p, std::size_t i, FlowTotals& totals, bool at_face) const {
  if (region_.contains(p.x[i], p.y[i], p.z[i])) return false;
  // Gas within outflow_margin of its support H outside stays (evolved, among the ghosts):
  // removed at the face, a particle leaves a hole that nothing refills and the boundary
  // becomes a sink (docs/multizoom.md).
  if (!at_face && prm_.outflow_margin > 0 && p.type[i] == static_cast<std::uint8_t>(Species::Gas) &&
      region_.distance(p.x[i], p.y[i], p.z[i]) < prm_.outflow_margin * p.hsml[i])
    return false;
  totals.out_n += 1;
  totals.out_mass += p.mass[i];
  return true;
}

}  // namespace multizoom::zoom
