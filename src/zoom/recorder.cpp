#include "multizoom/zoom/recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/zoom/gradients.hpp"

namespace multizoom::zoom {

double periodic_distance(const Region& r, const Periodicity& per, double x, double y, double z) {
  const double p[3] = {x, y, z};
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double c = r.lo[d] + 0.5 * r.size;
    const double e = std::max(0.0, std::abs(per.wrap(p[d] - c, d)) - 0.5 * r.size);
    d2 += e * e;
  }
  return std::sqrt(d2);
}

double face_distance(const Region& r, double x, double y, double z) {
  const double p[3] = {x, y, z};
  double d = INFINITY;
  for (int a = 0; a < 3; ++a) d = std::min({d, p[a] - r.lo[a], r.lo[a] + r.size - p[a]});
  return d;
}

double own_side(const Particles& p, std::size_t i, double mean_density) {
  const bool gas = p.type[i] == static_cast<std::uint8_t>(Species::Gas) && p.rho[i] > 0;
  const double rho = gas ? p.rho[i] : mean_density;
  return rho > 0 ? std::cbrt(p.mass[i] / rho) : 0.0;
}

Recorder::Recorder(const RecordParams& prm, io::BoundaryHeader header, std::filesystem::path dir,
                   const gravity::Solver& solver, sph::KernelType kernel, const Periodicity& per,
                   std::size_t n_particles)
    : prm_(prm),
      header_(std::move(header)),
      dir_(std::move(dir)),
      solver_(solver),
      kernel_(kernel),
      per_(per) {
  region_ = Region::centred(prm.center, prm.size);
  for (int d = 0; d < 3; ++d)
    if (per.box[d] > 0 &&
        (region_.lo[d] < 0 || region_.lo[d] + region_.size > per.box[d] * (1 + 1e-12)))
      throw InputError(fmt::format(
          "record.center, record.size: the region [{}, {}] along {} must lie inside the periodic "
          "box [0, {}]",
          region_.lo[d], region_.lo[d] + region_.size, "xyz"[d], per.box[d]));
  header_.lo = region_.lo;
  header_.size = region_.size;
  int g = prm.grid;
  if (g == 0) {
    // One node per two mean particle spacings of the run: with the near sources computed
    // directly, the grid carries only the field of matter at least 2 grid spacings away, which
    // this resolves as well as one node per spacing does (docs/multizoom.md) at 1/8 the cost.
    const double vol =
        per.box[0] > 0 ? per.box[0] * per.box[1] * per.box[2] : std::pow(region_.size, 3);
    const double spacing = std::cbrt(vol / std::max<std::size_t>(1, n_particles));
    const double per_node = prm.source_shell > 0 ? 2.0 : 1.0;
    g = std::clamp(static_cast<int>(std::lround(region_.size / (per_node * spacing))) + 1, 2, 128);
  }
  header_.grid = g;
  header_.source_shell = prm.source_shell * region_.size / (g - 1);
  const std::size_t g3 = static_cast<std::size_t>(g) * g * g;
  nx_.resize(g3);
  ny_.resize(g3);
  nz_.resize(g3);
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j)
      for (int k = 0; k < g; ++k) {
        const auto q = node_position(region_, g, i, j, k);
        const std::size_t n = (static_cast<std::size_t>(i) * g + j) * g + k;
        nx_[n] = q[0];
        ny_[n] = q[1];
        nz_[n] = q[2];
      }
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec)
    throw RunError(
        fmt::format("{}: cannot create the boundary folder: {}", dir_.string(), ec.message()));
}

void Recorder::remember_inside(const Particles& p) {
  inside_ids_.clear();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (region_.contains(p.x[i], p.y[i], p.z[i])) inside_ids_.push_back(p.id[i]);
  std::sort(inside_ids_.begin(), inside_ids_.end());
}

void Recorder::start(const Particles& p) {
  std::error_code ec;
  for (const auto& f : io::list_boundary_files(dir_)) std::filesystem::remove(f, ec);
  pending_.clear();
  pending_bytes_ = 0;
  remember_inside(p);
}

void Recorder::resume(std::uint64_t step, const Particles& p) {
  std::error_code ec;
  for (const auto& f : io::list_boundary_files(dir_)) {
    // The name says which step the file starts at: later files were written after the
    // checkpoint (complete or not) and are recorded again; earlier ones must be valid.
    const std::string name = f.filename().string();
    const std::string digits = name.substr(9, name.size() - 9 - 5);  // boundary_<digits>.hdf5
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(
          fmt::format("{}: not a boundary file name of this recording (expected "
                      "boundary_<first step>.hdf5); move it out of {}",
                      f.string(), dir_.string()));
    if (std::stoull(digits) > step) {
      std::filesystem::remove(f, ec);
      continue;
    }
    try {
      io::read_boundary_header(f);
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("{} (written before the checkpoint of step {}, so it must be "
                      "readable; restore it or restart from an earlier checkpoint)",
                      e.what(), step));
    }
  }
  pending_.clear();
  pending_bytes_ = 0;
  remember_inside(p);
}

RecordStats Recorder::record(std::uint64_t step, double time, const Particles& p,
                             const ExternalField& external) {
  io::BoundaryStep rec;
  rec.step = step;
  rec.time = time;
  const std::size_t n = p.size();
  // Tidal field: the solver on the particles outside, at the nodes.
  sx_.clear();
  sy_.clear();
  sz_.clear();
  sm_.clear();
  std::vector<std::size_t> inflow;
  std::vector<std::uint64_t> now_inside;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n; ++i) {
    if (region_.contains(p.x[i], p.y[i], p.z[i])) {
      now_inside.push_back(p.id[i]);
      if (!std::binary_search(inside_ids_.begin(), inside_ids_.end(), p.id[i])) inflow.push_back(i);
      // Also a near source when within its own volume's side of a face: split in the child, its
      // children outside tile the outside of the face (as the ghosts do; replay.cpp).
      if (header_.source_shell > 0 &&
          face_distance(region_, p.x[i], p.y[i], p.z[i]) < own_side(p, i, header_.mean_density))
        near.push_back(i);
    } else if (header_.source_shell > 0 &&
               periodic_distance(region_, per_, p.x[i], p.y[i], p.z[i]) < header_.source_shell) {
      near.push_back(i);
    } else {
      sx_.push_back(p.x[i]);
      sy_.push_back(p.y[i]);
      sz_.push_back(p.z[i]);
      sm_.push_back(p.mass[i]);
    }
  }
  std::sort(now_inside.begin(), now_inside.end());
  inside_ids_.swap(now_inside);
  const std::size_t g3 = nx_.size();
  ax_.assign(g3, 0.0);
  ay_.assign(g3, 0.0);
  az_.assign(g3, 0.0);
  pot_.assign(g3, 0.0);
  if (!sx_.empty()) {
    gravity::Sources s{sx_.data(), sy_.data(), sz_.data(), sm_.data(), sx_.size()};
    gravity::Targets t{nx_.data(), ny_.data(),  nz_.data(), ax_.data(), ay_.data(),
                       az_.data(), pot_.data(), g3,         false,      false};
    solver_.compute(s, t);
  }
  if (external)
    external(time, nx_.data(), ny_.data(), nz_.data(), g3, ax_.data(), ay_.data(), az_.data());
  rec.tidal.resize(3 * g3);
  for (std::size_t k = 0; k < g3; ++k) {
    rec.tidal[3 * k] = static_cast<float>(ax_[k]);
    rec.tidal[3 * k + 1] = static_cast<float>(ay_[k]);
    rec.tidal[3 * k + 2] = static_cast<float>(az_[k]);
  }
  // Ghosts: gas outside within margin * H of the region, and gas inside within its own volume's
  // side (m / rho)^(1/3) of a face: split in the child, the children of both that fall outside
  // tile the outside of every face (those inside are dropped there).
  const auto gas = static_cast<std::uint8_t>(Species::Gas);
  std::vector<std::size_t> ghosts;
  double hmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Cold gas (Phase 1) is not SPH: never a ghost (it enters the child as inflow only).
    if (p.type[i] != gas || p.phase[i] != 0 || !(p.hsml[i] > 0)) continue;
    bool take;
    if (region_.contains(p.x[i], p.y[i], p.z[i])) {
      take = p.rho[i] > 0 &&
             face_distance(region_, p.x[i], p.y[i], p.z[i]) < own_side(p, i, header_.mean_density);
    } else {
      take =
          periodic_distance(region_, per_, p.x[i], p.y[i], p.z[i]) < prm_.ghost_margin * p.hsml[i];
    }
    if (take) {
      ghosts.push_back(i);
      hmax = std::max(hmax, p.hsml[i]);
    }
  }
  // Gradients for the warm inflow only: cold inflow (not SPH) is split with zero gradients, so
  // that its children keep the parent's energy and cold-phase density (gradients taken from the
  // warm gas around it would mix the two phases).
  std::vector<std::size_t> gas_inflow;
  for (std::size_t i : inflow)
    if (p.type[i] == gas && p.phase[i] == 0 && p.hsml[i] > 0) {
      gas_inflow.push_back(i);
      hmax = std::max(hmax, p.hsml[i]);
    }
  // Gradients at ghosts and inflowing gas, from the gas near the region.
  std::vector<double> grads;
  if (!ghosts.empty() || !gas_inflow.empty()) {
    std::vector<std::size_t> targets = ghosts;
    targets.insert(targets.end(), gas_inflow.begin(), gas_inflow.end());
    std::vector<std::size_t> sources;
    const double reach = (prm_.ghost_margin + 1.0) * hmax;
    for (std::size_t i = 0; i < n; ++i)
      if (p.type[i] == gas && p.phase[i] == 0 && p.rho[i] > 0 &&
          periodic_distance(region_, per_, p.x[i], p.y[i], p.z[i]) < reach)
        sources.push_back(i);
    grads = sph_gradients(p, targets, sources, per_, kernel_);
  }
  auto copy = [&](const std::vector<std::size_t>& idx, Particles& out) { out = select(p, idx); };
  copy(ghosts, rec.ghosts);
  rec.ghost_grad.assign(grads.begin(),
                        grads.begin() + static_cast<std::ptrdiff_t>(6 * ghosts.size()));
  copy(inflow, rec.inflow);
  copy(near, rec.sources);
  rec.inflow_grad.assign(6 * inflow.size(), 0.0);
  {
    std::size_t g = 0;
    for (std::size_t k = 0; k < inflow.size(); ++k)
      if (p.type[inflow[k]] == gas && p.phase[inflow[k]] == 0 && p.hsml[inflow[k]] > 0) {
        std::copy_n(&grads[6 * (ghosts.size() + g)], 6, &rec.inflow_grad[6 * k]);
        ++g;
      }
  }
  RecordStats st{inflow.size(), ghosts.size()};
  // Bytes held until the flush (and, per file, by the replay's cache): particles at their
  // in-memory size, gradients, the grid.
  const std::size_t per_particle = particle_bytes();
  pending_bytes_ += (rec.inflow.size() + rec.ghosts.size() + rec.sources.size()) * per_particle +
                    (rec.inflow_grad.size() + rec.ghost_grad.size()) * sizeof(double) +
                    rec.tidal.size() * sizeof(float);
  pending_.push_back(std::move(rec));
  if (static_cast<std::int64_t>(pending_.size()) >= prm_.flush_steps ||
      pending_bytes_ >= static_cast<std::size_t>(prm_.flush_mib * 1048576.0))
    flush();
  return st;
}

void Recorder::flush() {
  if (pending_.empty()) return;
  io::write_boundary_file(dir_ / io::boundary_file_name(pending_.front().step), header_, pending_);
  pending_.clear();
  pending_bytes_ = 0;
}

}  // namespace multizoom::zoom
