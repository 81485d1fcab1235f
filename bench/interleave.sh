#!/usr/bin/env bash
# Times variants of one Google Benchmark row interleaved, best of ROUNDS runs each: the way to
# compare settings on a machine whose speed drifts from minute to minute (bench/README.md,
# "Machines"). Each variant is a string of environment assignments (e.g. "TREE_LEAF=24
# TREE_GROUP=128") or "-" for none; an assignment BIN=PATH runs the executable PATH instead (two
# builds compared: "BIN=/tmp/base/build/bench/bench_sph" "-").
#
# Usage: bench/interleave.sh ROUNDS EXECUTABLE FILTER VARIANT...
#   bench/interleave.sh 5 build/bench/bench_tree 'BM_TreeHernquist/N:100000/threads:1' \
#     "TREE_LEAF=8 TREE_GROUP=64" "TREE_LEAF=24 TREE_GROUP=128"
# Prints the best real time (benchmark's unit) per variant.
set -euo pipefail
if (($# < 4)); then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
rounds=$1 exe=$2 filter=$3
shift 3
variants=("$@")
declare -A best
for ((r = 0; r < rounds; ++r)); do
  for v in "${variants[@]}"; do
    envs=() run=$exe
    [[ $v != - ]] && read -r -a words <<<"$v" && for w in "${words[@]}"; do
      if [[ $w == BIN=* ]]; then run=${w#BIN=}; else envs+=("$w"); fi
    done
    t=$(env "${envs[@]}" OMP_WAIT_POLICY=passive "$run" --benchmark_filter="$filter" \
      --benchmark_min_time=0.5 2>/dev/null | awk '/real_time|^BM_/ && NF > 3 {print $2; exit}')
    [[ -z $t ]] && { echo "no timing for '$v' ($filter)" >&2; exit 1; }
    if [[ -z ${best[$v]:-} ]] || awk -v a="$t" -v b="${best[$v]}" 'BEGIN {exit !(a < b)}'; then
      best[$v]=$t
    fi
  done
done
for v in "${variants[@]}"; do printf '%s\t%s\n' "${best[$v]}" "$v"; done
