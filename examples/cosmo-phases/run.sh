#!/usr/bin/env bash
# The paper's section 4.2 experiment: a 20 Mpc/h box of 32^3 gas and 32^3 dark matter from z = 45
# to z = 2 with cooling, the warm and cold phases and sticky particles, run twice: with
# reionization heating of the cold gas (z = 15 to 6) and without. plot.py draws the warm and cold
# fractions against redshift and maps of both phases at z = 2 (the paper's Fig. 5).
#
# Usage: examples/cosmo-phases/run.sh OUTDIR [--set section.key=value]...
#   MULTIZOOM  executable to run (default: build/multizoom of this repository, built if missing)
#   THREADS    OpenMP threads (default: the OpenMP default, i.e. all cores)
# Writes OUTDIR/{ics.hdf5, heated/, unheated/ (snapshots at z = 15, 10, 6, 4, 3, 2, timeline.csv),
# fractions.png, maps.png, summary.txt}. About 25 minutes on 2 cores (1300 steps of 2.5 Myr each). Extra arguments go to both
# runs (e.g. --set cosmology.z_end=4 for a shorter look).
set -euo pipefail

# shellcheck source=../common.sh
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
example_setup 13 "$@"
shift
cp "$here/ic.yaml" "$here/run.yaml" "$out/"
"$exe" ic cosmo "$here/ic.yaml" --set "output.file=$out/ics.hdf5"
for variant in heated unheated; do
  heat=true
  [[ $variant == unheated ]] && heat=false
  "$exe" run "$here/run.yaml" --set "ics.file=$out/ics.hdf5" --set "output.dir=$out/$variant" \
    --set "reionization.enabled=$heat" "${threads[@]}" "$@"
done
"$py" "$here/plot.py" "$out"
