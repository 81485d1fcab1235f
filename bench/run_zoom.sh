#!/usr/bin/env bash
# Costs of the multi-zoom method on the pancake example (examples/pancake): the recording overhead
# (the low-resolution run with and without its `record` section) and the CPU time of each of the
# three runs (high resolution, low resolution recording, zoom), as user + system seconds of the
# process (on cores shared with other jobs, CPU time is the comparable figure; wall time is shown
# too). The paper (section 2.2.2): recording and replaying cost "no more than 25%".
#
# Usage: bench/run_zoom.sh [WORKDIR]   (default: a temporary folder, removed afterwards)
#   MULTIZOOM    executable (default: build/multizoom, built if missing)
#   CASE         tilted (default) or perpendicular
#   PANCAKE_RES  resolution of examples/pancake/run.sh (default small: 12^3 / 24^3)
#   THREADS      OpenMP threads (default 2)
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=common.sh
source "$repo/bench/common.sh"
bench_setup "$@"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
case=${CASE:-tilted}
threads=${THREADS:-2}

# The example makes the ICs, the configurations and one complete set of runs.
MULTIZOOM=$exe THREADS=$threads "$repo/examples/pancake/run.sh" "$case" "$work/example" >/dev/null
ex=$work/example

# Runs "$@" and prints "LABEL cpu_s wall_s" (CPU: user + system of the child).
timed() {
  local label=$1
  shift
  local t0 t1 c0 c1
  c0=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  c1=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
  awk -v l="$label" -v c="$((c1 - c0))" -v hz="$(getconf CLK_TCK)" -v w="$(echo "$t1 - $t0" | bc)" \
    'BEGIN { printf "%-28s %9.2f %9.2f\n", l, c / hz, w }'
}

low_cfg=$ex/lowres/zoom_level.yaml
printf "%-28s %9s %9s\n" "run ($case, ${PANCAKE_RES:-small})" "cpu_s" "wall_s"
# The same configuration without its record section (a top-level block of zoom_level.yaml).
awk '/^[^ ]/ { skip = ($0 ~ /^record:/) } !skip' "$low_cfg" >"$work/low_plain.yaml"
timed "lowres, no record" "$exe" run "$work/low_plain.yaml" --threads "$threads" \
  --set "output.dir=$work/low_plain"
timed "lowres, recording" "$exe" run "$low_cfg" --threads "$threads" \
  --set "output.dir=$work/low_rec"
timed "highres" "$exe" run "$ex/highres/used_parameters.yaml" --threads "$threads" \
  --set "output.dir=$work/high"
timed "zoom (replaying)" "$exe" run "$ex/zoom/zoom_level.yaml" --threads "$threads" \
  --set "output.dir=$work/zoom" --set "replay.dir=$work/low_rec/boundary"
