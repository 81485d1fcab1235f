#include "variables.hpp"

#include <cmath>

#include "multizoom/cosmology/comoving.hpp"

namespace multizoom::run {

void to_integration_variables(Particles& set, double a, double gamma, bool hydro) {
  const double f = std::pow(a, 1.5);
  for (auto* v : {&set.vx, &set.vy, &set.vz})
    for (double& x : *v) x *= f;
  if (hydro)
    for (std::size_t i = 0; i < set.size(); ++i)
      if (set.type[i] == static_cast<std::uint8_t>(Species::Gas))
        set.u[i] = cosmology::entropic_energy(set.u[i], a, gamma);
}

Particles to_snapshot_variables(const Particles& p, double a, double gamma, bool hydro) {
  Particles out = p;
  const double f = std::pow(a, -1.5);
  for (auto* v : {&out.vx, &out.vy, &out.vz})
    for (double& x : *v) x *= f;
  if (hydro)
    for (std::size_t k = 0; k < out.size(); ++k)
      if (out.type[k] == static_cast<std::uint8_t>(Species::Gas))
        out.u[k] = cosmology::physical_energy(out.u[k], a, gamma);
  return out;
}

}  // namespace multizoom::run
