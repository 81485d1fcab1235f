#!/usr/bin/env bash
# Radiative cooling of a uniform box: two densities (n_H = 1 and 0.1 cm^-3) cooling at constant
# density from 1e6 K (wss09, primordial) with steps of 1 Myr, and the warm-to-cold transition at
# 1e4 K; plot.py compares the mean temperature with an independent integration of the cooling law
# and draws the cooling curve the code uses against the published table.
#
# Usage: examples/cooling/run.sh OUTDIR [--set section.key=value]...
#   MULTIZOOM  executable to run (default: build/multizoom of this repository, built if missing)
#   THREADS    OpenMP threads (default: the OpenMP default, i.e. all cores)
# Writes OUTDIR/nH_1/, OUTDIR/nH_0.1/ (ics.hdf5, snapshot_*.hdf5 every 1 Myr, timeline.csv),
# cooling_history.png, cooling_curve.png and cooling_summary.txt; exits 1 when the comparison fails.
# Extra arguments are passed to `multizoom run` (e.g. --set cooling.model=kwh96 to see the
# primordial rate set; the reference stays the wss09 table).
set -euo pipefail

# shellcheck source=../common.sh
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
example_setup 13 "$@"
shift
times=$("$py" -c "print('[' + ','.join('%.7g' % (k * 1.0227e-3) for k in range(201)) + ']')")
for n_h in 1 0.1; do
  dir=$out/nH_$n_h
  mkdir -p "$dir"
  cp "$here/run.yaml" "$dir/"
  "$py" "$here/make_ics.py" "$dir/ics.hdf5" "$n_h" 1.0e6
  "$exe" run "$here/run.yaml" --set "ics.file=$dir/ics.hdf5" --set "output.dir=$dir" \
    --set "output.times=$times" "${threads[@]}" "$@"
done
MULTIZOOM=$exe "$py" "$here/plot.py" "$out"
