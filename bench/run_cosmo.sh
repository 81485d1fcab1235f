#!/usr/bin/env bash
# Cosmological ICs and comoving steps: times `multizoom ic cosmo` (Zel'dovich, dark matter + gas,
# P ~ k^-2, 20 Mpc/h) for 64^3 and 128^3 grids (peak memory by /usr/bin/time when available), and
# a gravity-only comoving run of the 64^3 dark matter from z = 45 (STEPS steps of 10 Myr; periodic
# tree + Ewald), printing particles per second per step for 1 and 2 threads.
#
# Usage: bench/run_cosmo.sh [WORKDIR]   (default: a temporary folder, removed afterwards)
#   MULTIZOOM  executable (default: build/multizoom, built if missing)
#   GRIDS      IC grids to time (default "64 128")
#   STEPS      comoving steps (default 10)
#   ML_GRIDS   multi-level IC grids: levels 1-3 of n^3 each (default "64"; "" to skip)
#   ML_ONLY    1: only the multi-level IC timings
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
grids=${GRIDS:-64 128}
steps=${STEPS:-10}
# shellcheck source=common.sh
source "$repo/bench/common.sh"
bench_setup "$@"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
timer=()
[[ -x /usr/bin/time ]] && timer=(/usr/bin/time -f "%e %M")

printf '%-22s %8s %12s %10s %14s\n' "job" "threads" "particles" "wall [s]" "peak [MiB]"
for n in $grids; do
  printf 'output: {file: ics_%s.hdf5}\ncosmo_ics: {n: %s, box: 20.0, store_displacement: false}\ncosmology: {z_begin: 45}\n' \
    "$n" "$n" >"$work/ic_$n.yaml"
  for t in 1 2; do
    start=$(date +%s.%N)
    if [[ ${#timer[@]} -gt 0 ]]; then
      out=$(OMP_NUM_THREADS=$t "${timer[@]}" "$exe" ic cosmo "$work/ic_$n.yaml" 2>&1 | tail -1)
      read -r wall kb <<<"$out"
      peak=$(awk -v k="$kb" 'BEGIN { printf "%.0f", k / 1024 }')
    else
      OMP_NUM_THREADS=$t "$exe" ic cosmo "$work/ic_$n.yaml" 2>/dev/null
      wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.2f", e - s }')
      peak="-"
    fi
    printf '%-22s %8s %12s %10s %14s\n' "ic cosmo ${n}^3" "$t" $((2 * n * n * n)) "$wall" "$peak"
  done
done

# Multi-level ICs (paper section 4.1): level 1 storing its displacement, then levels 2 and 3
# (half the side each, centred at the box centre), each from the previous file.
for n in ${ML_GRIDS-64}; do
  parent=""
  for lv in 1 2 3; do
    extra=""
    [[ $lv -gt 1 ]] && extra=", parent: ml_${n}_$((lv - 1)).hdf5, center: [10.0, 10.0, 10.0]"
    printf 'output: {file: ml_%s_%s.hdf5}\ncosmo_ics: {n: %s, box: 20.0%s}\ncosmology: {z_begin: 45}\n' \
      "$n" "$lv" "$n" "$extra" >"$work/ml_${n}_$lv.yaml"
    if [[ ${#timer[@]} -gt 0 ]]; then
      out=$(OMP_NUM_THREADS=2 "${timer[@]}" "$exe" ic cosmo "$work/ml_${n}_$lv.yaml" 2>&1 | tail -1)
      read -r wall kb <<<"$out"
      peak=$(awk -v k="$kb" 'BEGIN { printf "%.0f", k / 1024 }')
    else
      start=$(date +%s.%N)
      OMP_NUM_THREADS=2 "$exe" ic cosmo "$work/ml_${n}_$lv.yaml" 2>/dev/null
      wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.2f", e - s }')
      peak="-"
    fi
    printf '%-22s %8s %12s %10s %14s\n' "ic cosmo ${n}^3 level $lv" 2 $((2 * n * n * n)) "$wall" "$peak"
  done
done
[[ ${ML_ONLY:-0} == 1 ]] && exit 0

# Comoving gravity-only steps on the 64^3 dark matter (gas off: no gas in these ICs).
printf 'output: {file: dm64.hdf5}\ncosmo_ics: {n: 64, box: 20.0, gas: false}\ncosmology: {z_begin: 45}\n' \
  >"$work/ic_dm.yaml"
"$exe" ic cosmo "$work/ic_dm.yaml" 2>/dev/null
dt=7.16e-6  # 10 Myr in (Mpc/h) / (km/s) for h = 0.7
# z_end of STEPS steps after z = 45 in flat LCDM (0.3 / 0.7, H0 = 100):
# t(a) = 2 / (3 H0 sqrt(OL)) asinh(sqrt(OL / Om) a^1.5), inverted.
z_end=$(awk -v s="$steps" -v dt="$dt" 'BEGIN {
  om = 0.3; ol = 0.7; h0 = 100; c = 2 / (3 * h0 * sqrt(ol)); a0 = 1 / 46;
  x = sqrt(ol / om) * a0 ^ 1.5; t = c * log(x + sqrt(x * x + 1)) + s * dt;
  y = t / c; sh = (exp(y) - exp(-y)) / 2; a = (sqrt(om / ol) * sh) ^ (2 / 3);
  printf "%.10g", 1 / a - 1 }')
cat >"$work/run.yaml" <<YAML
ics: {file: dm64.hdf5}
box: {periodic: true}
units: {length_in_cm: 4.408110830701953e+24, mass_in_g: 2.8405857142857142e+43, velocity_in_cm_per_s: 1.0e+5}
cosmology: {enabled: true, z_begin: 45, z_end: $z_end}
time: {dt: $dt}
output: {dir: out}
gravity: {softening: 0.015}
hydro: {enabled: false}
checkpoint: {every_steps: 0}
YAML
for t in 1 2; do
  rm -rf "$work/out"
  start=$(date +%s.%N)
  OMP_NUM_THREADS=$t "$exe" run "$work/run.yaml" --threads "$t" 2>"$work/run_$t.log"
  wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.2f", e - s }')
  nsteps=$(tail -1 "$work/out/timeline.csv" | cut -d, -f1)
  rate=$(awk -v w="$wall" -v n="$nsteps" 'BEGIN { printf "%.3g", 262144 * n / w }')
  grav=$(awk '$1 == "gravity" && $2 ~ /^[0-9.]+$/ { print $2 }' "$work/run_$t.log" | head -1)
  step_rate=$(awk -v g="$grav" -v n="$nsteps" 'BEGIN { printf "%.3g", 262144 * (n + 1) / g }')
  printf '%-22s %8s %12s %10s %14s   %s steps: %s particles/s whole run, %s per force computation\n' \
    "comoving steps 64^3" "$t" 262144 "$wall" "-" "$nsteps" "$rate" "$step_rate"
done
