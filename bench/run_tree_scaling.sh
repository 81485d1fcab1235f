#!/usr/bin/env bash
# Runs the tree benchmarks and prints the tables of bench/README.md:
#  1. full self-gravity (theta = 0.8, quadrupoles) of the Hernquist sphere and of the clustered
#     periodic box at N = 1e5 and 1e6, 1 and 2 threads: best wall time of REPS repetitions,
#     particles/s, CPU time (1 thread: the per-core figure, less sensitive to other load), build and
#     walk seconds, interactions per particle; then the cost ratio of 1e6 to 1e5 (N log N predicts
#     10 log(1e6) / log(1e5) = 12; the goal is < 14);
#  2. the interaction kernels (interactions/s), the peak FMA rate and the kernels' fraction of it;
#  3. the GADGET-4 z = 0 box with the relative criterion (gadget_box_compare: accuracy against
#     direct Ewald summation on 300 targets and the median of 5 timings, 2 threads);
#  4. the peak memory of one computation at N = 1e6 (tree_memory).
#
# Usage: bench/run_tree_scaling.sh            (builds build-bench/ if needed)
#   BUILD   build directory (default build-bench of this repository)
#   REPS    repetitions of the gbench tree benchmarks (default 3)
#   TOLS    tolerances for gadget_box_compare (default "0.005 0.01 0.02 0.03 0.05")
#   SKIP    any of "tree kernels gadget memory" to skip parts
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD:-$repo/build-bench}
reps=${REPS:-3}
tols=${TOLS:-0.005 0.01 0.02 0.03 0.05}
skip=${SKIP:-}
if [[ ! -x $build/bench/bench_tree || ! -x $build/bench/gadget_box_compare ]]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${MULTIZOOM_JOBS:-2}" --target bench_tree gadget_box_compare \
    tree_memory accuracy_table >/dev/null
fi
bin=$build/bench
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo

if [[ $skip != *tree* ]]; then
  "$bin/bench_tree" --benchmark_filter='BM_Tree(Hernquist|ClusteredBox|GadgetBox)' \
    --benchmark_repetitions="$reps" --benchmark_format=json --benchmark_out="$work/tree.json" \
    --benchmark_out_format=json >/dev/null 2>"$work/tree.err" || { cat "$work/tree.err" >&2; exit 1; }
  python3 - "$work/tree.json" <<'EOF'
import json, math, sys, collections
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type") == "iteration"]
best = collections.OrderedDict()
for b in runs:
    name = b["run_name"]
    s = 1e-3 if b["time_unit"] == "ms" else 1.0
    t, c = b["real_time"] * s, b["cpu_time"] * s
    prev = best.get(name)
    if prev is None or t < prev["t"]:
        best[name] = dict(t=t, c=min(c, prev["c"]) if prev else c, b=b)
    else:
        prev["c"] = min(prev["c"], c)
def args(name):
    parts = name.split("/")
    return parts[0], dict(p.split(":") for p in parts[1:] if ":" in p)
print("| case | N | threads | best wall time (s) | particles/s | per core | CPU time (s) | build (s) | walk (s) | node int./part. | particle int./part. |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
cost = {}
for name, r in best.items():
    fam, a = args(name)
    b = r["b"]
    th = int(a["threads"])
    fam_s = fam.replace("BM_Tree", "")
    if fam == "BM_TreeGadgetBox":
        n = 32768
        fam_s += " (relative 0.005)" if a.get("relative") == "1" else " (theta 0.8)"
    else:
        n = int(a["N"])
    cost[(fam_s, th, n)] = r["t"]
    print(f"| {fam_s} | {n:.0e} | {th} | {r['t']:.3f} | {n / r['t']:.3g} | {n / r['t'] / th:.3g} | "
          f"{r['c']:.3f} | {b['build_s']:.3f} | {b['walk_s']:.3f} | {b['node_int/part']:.0f} | "
          f"{b['part_int/part']:.0f} |")
print()
print("cost ratio of N = 1e6 to N = 1e5 (best wall times; N log N predicts "
      f"{10 * math.log(1e6) / math.log(1e5):.1f}, goal < 14):")
print("| case | threads | t(1e6) / t(1e5) | goal met |")
print("|---|---:|---:|---|")
for (fam, th, n), t in cost.items():
    if n == 100000 and (fam, th, 1000000) in cost:
        ratio = cost[(fam, th, 1000000)] / t
        print(f"| {fam} | {th} | {ratio:.2f} | {'yes' if ratio < 14 else 'NO'} |")
EOF
  echo
fi

if [[ $skip != *kernels* ]]; then
  "$bin/bench_tree" --benchmark_filter='BM_(Kernel|PeakFMA|EwaldLookup)' --benchmark_repetitions="$reps" \
    --benchmark_format=json --benchmark_out="$work/k.json" --benchmark_out_format=json \
    >/dev/null 2>"$work/k.err" || { cat "$work/k.err" >&2; exit 1; }
  python3 - "$work/k.json" <<'EOF'
import json, sys
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type") == "iteration"]
best = {}
for b in runs:
    for key in ("interactions/s", "flops", "lookups/s"):
        if key in b:
            best[b["run_name"]] = max(best.get(b["run_name"], 0), b[key])
peak = max(v for k, v in best.items() if k.startswith("BM_PeakFMA"))
# Floating-point operations per interaction, counted in the AVX2 loops that GCC generates from
# src/gravity/kernels.cpp (FMA = 2, rsqrt = 1; see bench/README.md).
flops = {"BM_KernelQuadrupole": 60, "BM_KernelMonopole": 25, "BM_KernelParticles": 25}
print(f"peak (best of the AVX2 and, where built, AVX-512 FMA chains, one core): {peak / 1e9:.1f} GFLOP/s single precision")
print("| kernel | list length | interactions/s | flops/interaction | GFLOP/s | fraction of peak |")
print("|---|---:|---:|---:|---:|---:|")
for name, v in best.items():
    fam = name.split("/")[0]
    if fam in flops:
        f = flops[fam]
        print(f"| {fam.replace('BM_Kernel', '')} | {name.split(':')[1]} | {v:.3g} | {f} | "
              f"{v * f / 1e9:.1f} | {v * f / peak:.0%} |")
print(f"Ewald correction lookups (trilinear, 10 values): {best['BM_EwaldLookup']:.3g} /s")
EOF
  echo
fi

if [[ $skip != *gadget* ]]; then
  # shellcheck disable=SC2086
  THREADS=2 REPEAT=5 "$bin/gadget_box_compare" $tols
  echo
fi

if [[ $skip != *memory* ]]; then
  "$bin/tree_memory" hernquist 1000000
  "$bin/tree_memory" box 1000000
  echo
fi
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
