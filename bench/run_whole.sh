#!/usr/bin/env bash
# Times a whole `multizoom run` of the Plummer example (N = 1024, 500 steps of dt = 0.002; ICs
# read, forces, kicks and drifts, a timeline row every step, one snapshot, checkpoints) with direct
# summation and with the tree, each with 1 and 2 OpenMP threads, and prints steps/s, particles per
# second (N * steps / wall) and peak memory.
#
# Usage: bench/run_whole.sh [WORKDIR]     (default: a temporary folder, removed afterwards)
#   MULTIZOOM  executable (default: build/multizoom of this repository, built if missing)
#   STEPS      number of steps (default 500)
#   METHODS    gravity methods to time (default "direct tree")
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
example=$repo/examples/plummer
steps=${STEPS:-500}
methods=${METHODS:-direct tree}
dt=0.002
n=1024

# shellcheck source=common.sh
source "$repo/bench/common.sh"
bench_setup "$@"

"$exe" ic plummer "$example/ic.yaml" --set "output.file=$work/ics.hdf5" --set "plummer.n=$n" \
  2>/dev/null
t_end=$(awk -v s="$steps" -v dt="$dt" 'BEGIN { printf "%.10g", s * dt }')

timer=()
[[ -x /usr/bin/time ]] && timer=(/usr/bin/time -v)

echo "multizoom run, Plummer sphere N = $n, $steps steps, $(nproc) cores ($(cut -d' ' -f1 /proc/loadavg) load," \
  "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}):"
printf '%-8s %-8s %10s %10s %14s %10s\n' gravity threads wall_s steps/s particles/s peak_MiB
for method in $methods; do
  for threads in 1 2; do
    out=$work/run_${method}_t$threads
    rm -rf "$out"
    log=$work/log_${method}_t$threads.txt
    start=$(date +%s.%N)
    "${timer[@]}" "$exe" run "$example/run.yaml" --threads "$threads" \
      --set "ics.file=$work/ics.hdf5" --set "output.dir=$out" --set "gravity.method=$method" \
      --set "time.dt=$dt" --set "time.end=$t_end" --set "output.times=[$t_end]" 2>"$log" ||
      { cat "$log" >&2; exit 1; }
    stop=$(date +%s.%N)
    if [[ ${#timer[@]} -gt 0 ]]; then
      peak=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); printf "%.1f", $2 / 1024 }' "$log")
    else
      peak=$(awk '/^peak memory:/ { print $3 }' "$log")
    fi
    awk -v t0="$start" -v t1="$stop" -v s="$steps" -v n="$n" -v th="$threads" -v pk="$peak" \
      -v m="$method" \
      'BEGIN { w = t1 - t0; printf "%-8s %-8d %10.3f %10.1f %14.4g %10s\n", m, th, w, s / w, n * s / w, pk }'
  done
done
for method in $methods; do
  echo
  echo "phase table of the $method run with 2 threads:"
  sed -n '/^phase/,/^peak memory/p' "$work/log_${method}_t2.txt"
done
