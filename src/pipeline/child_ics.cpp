#include "multizoom/pipeline/child_ics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/zoom/gradients.hpp"
#include "multizoom/zoom/split.hpp"

namespace multizoom::pipeline {

namespace {

// The image of coordinate x (axis d) nearest the region's centre when the axis is periodic.
double nearest_image(double x, int d, const ChildIcParams& prm) {
  const double L = prm.box[d];
  if (!(L > 0)) return x;
  const double c = prm.region.lo[d] + 0.5 * prm.region.size;
  return x - L * std::round((x - c) / L);
}

// Puts a coordinate back into [0, L) on a periodic axis.
double wrap_into_box(double x, double L) {
  if (!(L > 0)) return x;
  x -= L * std::floor(x / L);
  return x >= L ? 0.0 : x;
}

}  // namespace

Particles make_child_ics(Particles& parent, const ChildIcParams& prm, ChildIcStats* stats) {
  const int k = zoom::refine_side(prm.refine);
  if (k == 0) throw InputError(fmt::format("refine {}: not a cube (1, 8, 27, ...)", prm.refine));
  Periodicity per;
  per.box = prm.box;

  // Gas without densities (e.g. ICs from a generator): densities and H as the run would get them.
  const auto gas_t = static_cast<std::uint8_t>(Species::Gas);
  std::vector<std::size_t> gas;
  bool missing = false;
  double dm_mass = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) {
    if (parent.type[i] == gas_t) {
      gas.push_back(i);
      missing = missing || !(parent.rho[i] > 0) || !(parent.hsml[i] > 0);
    } else {
      dm_mass += parent.mass[i];
    }
  }
  if (missing && !gas.empty()) sph::compute_density(parent, per, prm.density);

  // Mean density of the collisionless species: over the periodic box, else over the region.
  double dm_volume = prm.box[0] * prm.box[1] * prm.box[2];
  if (!(dm_volume > 0)) {
    dm_mass = 0;
    for (std::size_t i = 0; i < parent.size(); ++i)
      if (parent.type[i] != gas_t && prm.region.contains(parent.x[i], parent.y[i], parent.z[i]))
        dm_mass += parent.mass[i];
    dm_volume = std::pow(prm.region.size, 3);
  }
  const double dm_density = dm_mass / dm_volume;

  // Parents whose volume (side (m / rho)^(1/3)) can reach into the region.
  std::vector<std::size_t> sel;
  for (std::size_t i = 0; i < parent.size(); ++i) {
    const bool is_gas = parent.type[i] == gas_t;
    const double rho = is_gas ? parent.rho[i] : dm_density;
    const double reach = k == 1 ? 0.0 : std::cbrt(parent.mass[i] / rho);
    const double d =
        prm.region.distance(nearest_image(parent.x[i], 0, prm), nearest_image(parent.y[i], 1, prm),
                            nearest_image(parent.z[i], 2, prm));
    if (d <= reach) sel.push_back(i);
  }

  Particles sub;
  sub.resize(sel.size());
  std::vector<std::size_t> sub_gas, sub_gas_in_parent;
  for (std::size_t j = 0; j < sel.size(); ++j) {
    const std::size_t i = sel[j];
    copy_row(sub, j, parent, i);
    if (sub.type[j] == gas_t) {
      sub_gas.push_back(j);
      sub_gas_in_parent.push_back(i);
    }
  }

  // Gradients of rho and u at the selected gas, over all the parent's gas.
  std::vector<double> grad;
  if (k > 1 && !sub_gas.empty()) {
    const std::vector<double> g =
        zoom::sph_gradients(parent, sub_gas_in_parent, gas, per, prm.density.kernel);
    grad.assign(6 * sub.size(), 0.0);
    for (std::size_t a = 0; a < sub_gas.size(); ++a)
      std::copy(g.begin() + 6 * a, g.begin() + 6 * a + 6, grad.begin() + 6 * sub_gas[a]);
  }

  std::uint64_t next_id = 1;
  for (std::uint64_t id : parent.id) next_id = std::max(next_id, id + 1);
  zoom::SplitParams sp;
  sp.refine = prm.refine;
  sp.dispersion = 0.0;
  sp.G = prm.G;
  sp.dm_density = dm_density;
  sp.seed = prm.seed;
  Particles all = zoom::split_particles(sub, grad, sp, 0, false, next_id);

  // Keep the children inside the region, in the box's frame.
  Particles out;
  std::size_t n = 0;
  out.resize(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const double x = nearest_image(all.x[i], 0, prm), y = nearest_image(all.y[i], 1, prm),
                 z = nearest_image(all.z[i], 2, prm);
    if (!prm.region.contains(x, y, z)) continue;
    copy_row(out, n, all, i);
    out.x[n] = wrap_into_box(x, prm.box[0]);
    out.y[n] = wrap_into_box(y, prm.box[1]);
    out.z[n] = wrap_into_box(z, prm.box[2]);
    ++n;
  }
  out.resize(n);
  if (stats) {
    stats->parents = sel.size();
    stats->children = n;
    stats->densities_computed = missing && !gas.empty();
  }
  return out;
}

}  // namespace multizoom::pipeline
