#pragma once
// Private to the run library: the one place that converts between the variables of snapshots and
// ICs (GADGET's: velocities u = sqrt(a) dx/dt, physical internal energy u) and the integration
// variables of comoving runs (momenta p = a^2 dx/dt = a^1.5 u, entropic energy
// u~ = a^(3 (gamma - 1)) u). Densities and smoothing lengths stay comoving in both. Checkpoints
// keep the integration variables untouched (restarts stay bit for bit): only loading ICs (and
// ghosts.file) and writing snapshots convert.
#include "multizoom/core/particles.hpp"

namespace multizoom::run {

// Snapshot variables to integration variables at scale factor a, in place (the gas's u only
// when `hydro`).
void to_integration_variables(Particles& set, double a, double gamma, bool hydro);

// Integration variables to snapshot variables at scale factor a: a converted copy.
Particles to_snapshot_variables(const Particles& p, double a, double gamma, bool hydro);

}  // namespace multizoom::run
