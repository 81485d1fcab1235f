#include "multizoom/run/run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "driver.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/morton.hpp"
#include "multizoom/core/output_lock.hpp"
#include "multizoom/core/parallel.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/cosmology/comoving.hpp"
#include "multizoom/gravity/direct.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/io/snapshot.hpp"

namespace multizoom::run {

Particles load_initial_conditions(const RunConfig& c, std::array<double, 3>& box) {
  io::Snapshot snap = io::read_snapshot(c.ics_file);
  box = c.box ? *c.box : snap.info.box;
  if (c.periodic) {
    for (int d = 0; d < 3; ++d)
      if (!(box[d] > 0))
        throw InputError(
            fmt::format("{}: box.periodic is true but no box size is known (set "
                        "box.size or write /Header/BoxSize in {})",
                        c.origin, c.ics_file.string()));
    io::check_inside_box(snap.particles, box, c.ics_file.string());
    if (c.gravity.enabled && !(box[0] == box[1] && box[1] == box[2]))
      throw InputError(
          fmt::format("{}: /Header/BoxSize: periodic gravity needs a cube, got [{}, {}, "
                      "{}]",
                      c.ics_file.string(), box[0], box[1], box[2]));
  }
  if (snap.particles.size() == 0)
    throw InputError(fmt::format("{}: the file holds no particles", c.ics_file.string()));
  if (snap.info.has_units) {
    const Units& f = snap.info.units;
    const Units& r = c.units;
    auto differ = [](double a, double b) { return std::abs(a / b - 1.0) > 1e-6; };
    if (f.physical && r.physical &&
        (differ(f.length_in_cm, r.length_in_cm) || differ(f.mass_in_g, r.mass_in_g) ||
         differ(f.velocity_in_cm_per_s, r.velocity_in_cm_per_s)))
      std::fprintf(stderr,
                   "warning: %s records units (%s) that differ from the run's (%s); values are "
                   "used as they are, without conversion\n",
                   c.ics_file.c_str(), f.describe().c_str(), r.describe().c_str());
  }
  return std::move(snap.particles);
}

Particles load_ghosts(const RunConfig& c, const std::array<double, 3>& box) {
  if (c.ghosts_file.empty()) return {};
  io::Snapshot snap = io::read_snapshot(c.ghosts_file);
  Particles& g = snap.particles;
  const std::string f = c.ghosts_file.string();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.type[i] != static_cast<std::uint8_t>(Species::Gas))
      throw InputError(
          fmt::format("{}: ghosts must be gas particles (PartType0); particle {} is "
                      "of type {}",
                      f, g.id[i], g.type[i]));
    if (!(g.rho[i] > 0) || !(g.hsml[i] > 0))
      throw InputError(
          fmt::format("{}: /PartType0/Density and SmoothingLength: ghosts need both, "
                      "positive (particle {} has {} and {})",
                      f, g.id[i], g.rho[i], g.hsml[i]));
  }
  if (c.periodic) io::check_inside_box(g, box, f);
  return std::move(snap.particles);
}

long long run(const RunConfig& c, const std::optional<std::filesystem::path>& restart,
              bool output_locked) {
  Driver d(c, restart, output_locked);
  return d.run();
}

}  // namespace multizoom::run
