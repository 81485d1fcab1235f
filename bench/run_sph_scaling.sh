#!/usr/bin/env bash
# Runs the SPH benchmarks and prints the tables of bench/README.md:
#  1. bench_sph for every N in NS (default "100000 1000000"), 25, 48 and 64 neighbours, 1 and 2
#     threads: particle updates per second (best wall time of REPS repetitions) and per core for the
#     neighbour search alone (per particle, and grouped as the SPH loops do it), the density loop (H already converged), the force loop and a full
#     step (drift, density from the previous H, forces, kick); the CPU time of the calling thread
#     per step (what a quiet core would take: with passive waiting it counts only its own work);
#     what the walk examines per particle (cells tested, candidates, neighbours inside H); the
#     step's phases; the cost of the periodic wrap (the same queries in an open box);
#  2. the peak memory of one full step (sph_memory) for each N at 48 neighbours, 1 and 2 threads.
#
# Usage: bench/run_sph_scaling.sh            (builds build-bench/ if needed)
#   BUILD   build directory (default build-bench of this repository)
#   NS      particle numbers (default "100000 1000000"; each is rounded to a cube n1^3)
#   REPS    repetitions (default 1; the 1e6 benchmarks take 5-60 s each)
#   SKIP    any of "bench memory" to skip parts
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD:-$repo/build-bench}
ns=${NS:-100000 1000000}
reps=${REPS:-1}
skip=${SKIP:-}
if [[ ! -x $build/bench/bench_sph || ! -x $build/bench/sph_memory ]]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${MULTIZOOM_JOBS:-2}" --target bench_sph sph_memory >/dev/null
fi
bin=$build/bench
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo

if [[ $skip != *bench* ]]; then
  SPH_N="$ns" "$bin/bench_sph" --benchmark_repetitions="$reps" --benchmark_min_time=0.5 \
    --benchmark_format=json --benchmark_out="$work/sph.json" --benchmark_out_format=json \
    >/dev/null 2>"$work/sph.err" || { cat "$work/sph.err" >&2; exit 1; }
  python3 - "$work/sph.json" <<'EOF'
import json, sys, collections
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type") == "iteration"]
best = collections.OrderedDict()  # run_name -> (best wall s, best cpu s, benchmark entry)
for b in runs:
    s = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}.get(b["time_unit"], 1.0)
    t, c = b["real_time"] * s, b["cpu_time"] * s
    prev = best.get(b["run_name"])
    if prev is None or t < prev[0]:
        best[b["run_name"]] = (t, min(c, prev[1]) if prev else c, b)
    else:
        best[b["run_name"]] = (prev[0], min(c, prev[1]), prev[2])
def key(name):
    parts = name.split("/")
    a = dict(p.split(":") for p in parts[1:] if ":" in p)
    return parts[0], int(a["N"]), int(a.get("ngb", 0)), int(a["threads"]), int(a.get("leaf", 0))
res = {key(n): v for n, v in best.items()}
def g(fam, n, ngb, th, leaf=0):
    return res.get((fam, n, ngb, th, leaf))
Ns = sorted({k[1] for k in res})
print("Particle updates per second (best wall time; per core = / threads; 'CPU' = N / (threads x "
      "CPU time of the calling thread per evaluation): what a quiet core gives, threads balanced):")
print("| N | ngb | threads | per-particle search | grouped search | density | forces | full step | "
      "step per core | step per core (CPU) | in H | candidates (per particle) | cells tested | "
      "group list per target |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in Ns:
    for ngb in (25, 48, 64):
        for th in (1, 2):
            nb, de, fo, st = (g(f, n, ngb, th) for f in
                              ("BM_SphNeighbours", "BM_SphDensity", "BM_SphForces", "BM_SphStep"))
            gg = g("BM_SphGroupGather", n, ngb, th)
            if not all((nb, de, fo, st, gg)):
                continue
            N = nb[2]["N"]
            print(f"| {N:.3g} | {ngb} | {th} | {N / nb[0]:.3g} | {N / gg[0]:.3g} | {N / de[0]:.3g} | "
                  f"{N / fo[0]:.3g} | "
                  f"**{N / st[0]:.3g}** | {N / st[0] / th:.3g} | {N / st[1] / th:.3g} | "
                  f"{nb[2]['ngb_in_H']:.1f} | {nb[2]['cand/part']:.0f} | {nb[2]['nodes/part']:.0f} | "
                  f"{gg[2]['list/target']:.0f} |")
print()
print("Where the time of a full step goes (1 thread; seconds per step from the step's phase timers; "
      "walk = the per-particle neighbour search alone at the converged H, grouped walk = the SPH "
      "loops' grouped gather alone, tree = one gas-tree build):")
print("| N | ngb | step (s) | density (s) | forces (s) | drift + kick (s) | walk (s) | grouped walk (s) | "
      "tree (s) | density / walk | forces / walk | wrap share of the walk |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in Ns:
    tree = g("BM_SphTreeBuild", n, 0, 1)
    for ngb in (25, 48, 64):
        st, nb = g("BM_SphStep", n, ngb, 1), g("BM_SphNeighbours", n, ngb, 1)
        gg = g("BM_SphGroupGather", n, ngb, 1)
        if not (st and nb and gg):
            continue
        b = st[2]
        op = g("BM_SphNeighboursOpen", n, ngb, 1)
        wrap = ""
        if op:  # time per candidate, periodic against open
            per_c = nb[1] / nb[2]["cand/part"]
            open_c = op[1] / op[2]["cand/part"]
            wrap = f"{1 - open_c / per_c:.0%}"
        print(f"| {b['N']:.3g} | {ngb} | {st[0]:.3f} | {b['density_s']:.3f} | {b['forces_s']:.3f} | "
              f"{b['drift_s'] + b['kick_s']:.4f} | {nb[0]:.3f} | {gg[0]:.3f} | "
              f"{tree[0] if tree else float('nan'):.4f} | "
              f"{b['density_s'] / nb[0]:.2f} | {b['forces_s'] / nb[0]:.2f} | {wrap} |")
print()
print("Per-particle neighbour search (48 neighbours, 1 thread) against the leaf size of the tree "
      "(the SPH loops' grouped walks use leaves of 48):")
print("| N | leaf size | wall (s) | CPU (s) | us per particle (CPU) | cells tested | candidates | in H |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in Ns:
    for leaf in (4, 8, 16, 32, 64):
        r = g("BM_SphNeighbours", n, 48, 1) if leaf == 16 else g("BM_SphNeighboursLeaf", n, 48, 1, leaf)
        if r:
            b = r[2]
            print(f"| {b['N']:.3g} | {leaf} | {r[0]:.3f} | {r[1]:.3f} | {1e6 * r[1] / b['N']:.2f} | "
                  f"{b['nodes/part']:.0f} | {b['cand/part']:.0f} | {b['ngb_in_H']:.1f} |")
print()
print("Tree build alone (the gas tree: one per step, shared by the density and force loops):")
print("| N | threads | build (s) | particles/s | nodes per particle |")
print("|---:|---:|---:|---:|---:|")
for n in Ns:
    for th in (1, 2):
        t = g("BM_SphTreeBuild", n, 0, th)
        if t:
            print(f"| {t[2]['N']:.3g} | {th} | {t[0]:.4f} | {t[2]['N'] / t[0]:.3g} | {t[2]['nodes/part']:.3f} |")
EOF
  echo
fi

if [[ $skip != *memory* ]]; then
  for n in $ns; do
    for th in 1 2; do
      THREADS=$th "$bin/sph_memory" "$n" 48
    done
  done
  echo
fi
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
