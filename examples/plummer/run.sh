#!/usr/bin/env bash
# Plummer sphere in equilibrium: makes the ICs, runs 5000 leapfrog steps with direct-summation
# gravity, and plots energy/momentum conservation and the Lagrangian radii against the analytic
# profile.
#
# Usage: examples/plummer/run.sh OUTDIR [--set section.key=value]...
#   MULTIZOOM  executable to run (default: build/multizoom of this repository, built if missing)
#   THREADS    OpenMP threads (default: the OpenMP default, i.e. all cores)
#   MAX_ENERGY_ERROR  fail when max |E - E0| / |E0| exceeds it (default 1e-4 with direct
#                     summation, 1e-3 with the tree: gravity.method of used_parameters.yaml)
#   OMP_WAIT_POLICY   default passive here: idle OpenMP threads sleep instead of spinning (on cores
#                     shared with other jobs, spinning makes 2-thread runs several times slower)
# Writes OUTDIR/{ics.hdf5, snapshot_000N.hdf5, timeline.csv, used_parameters.yaml, checkpoints/,
# energy.png, lagrangian.png}. Extra arguments are passed to `multizoom run`.
set -euo pipefail

# shellcheck source=../common.sh
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
example_setup 14 "$@"
shift

# Keep the configurations next to the results; the paths are given absolutely with --set.
cp "$here/ic.yaml" "$here/run.yaml" "$out/"
"$exe" ic plummer "$here/ic.yaml" --set "output.file=$out/ics.hdf5"
"$exe" run "$here/run.yaml" --set "ics.file=$out/ics.hdf5" --set "output.dir=$out" \
  "${threads[@]}" "$@"

# The tree's force errors put the energy error near 2e-4 (README.md), direct summation near 2e-6.
method=$(awk '/^gravity:/ {g = 1; next} /^[^ ]/ {g = 0} g && $1 == "method:" {print $2}' \
  "$out/used_parameters.yaml")
[[ $method == tree ]] && max_error=1e-3 || max_error=1e-4
"$py" "$here/plot_energy.py" "$out" --max-energy-error "${MAX_ENERGY_ERROR:-$max_error}"
"$py" "$here/plot_lagrangian.py" "$out"
